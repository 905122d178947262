// Where the node's CAN frames come from: a SocketCAN interface on a robot,
// or a simulator on a developer's machine (wtim::sim, a target of its own),
// behind one interface, so that the onboard library links no simulator.
#pragma once

#include <iosfwd>
#include <memory>

#include "wtim/drivers/fd_transport.hpp"
#include "wtim/node/node_config.h"

namespace wtim::node {

class RobotInputs;

class CanSource {
 public:
  virtual ~CanSource() = default;
  /// The bus end the node reads and writes frames on.
  virtual drivers::FdTransport& transport() = 0;
  /// Starts the frames flowing (a simulator's thread); after the reader.
  virtual void start() {}
  virtual void stop() {}
  /// Hands over the non-CAN inputs the source produced since the last call
  /// (a simulator's ground speed, drawbar pull, sinkage), as LCM would.
  virtual void poll_inputs(RobotInputs* /*inputs*/) {}
  /// Drivetrain calibration spins lifted wheels.  A simulator lifts its own;
  /// on a robot the user lifts them, and this is false.
  virtual bool lift_wheels() { return false; }
};

/// The config's SocketCAN interface ([can]).  nullptr, with the reason on
/// `err`, when it cannot be opened.
std::unique_ptr<CanSource> open_socket_can(const NodeConfig& config, std::ostream& err);

}  // namespace wtim::node
