#include "wtim/node/can_source.h"

#include <optional>
#include <ostream>

#include "wtim/drivers/can_socket.hpp"

namespace wtim::node {

namespace {

class SocketCanSource : public CanSource {
 public:
  explicit SocketCanSource(drivers::CanSocket socket) : socket_(std::move(socket)) {}
  drivers::FdTransport& transport() override { return socket_.transport(); }

 private:
  drivers::CanSocket socket_;
};

}  // namespace

std::unique_ptr<CanSource> open_socket_can(const NodeConfig& config, std::ostream& err) {
  drivers::CanOpenError e;
  std::optional<drivers::CanSocket> socket = drivers::CanSocket::open(socket_options(config.can), e);
  if (!socket) {
    // Named by the key that chose it, as every config error is.
    err << "wtim-node: " << config.source << ": key 'can.interface' = '" << config.can.interface
        << "': " << e.message() << "\n";
    return nullptr;
  }
  return std::make_unique<SocketCanSource>(std::move(*socket));
}

}  // namespace wtim::node
