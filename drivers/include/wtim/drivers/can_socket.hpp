// A SocketCAN CAN_RAW socket bound to one interface.
//
// Opening is the init-time edge: it may allocate and it reports failure as a
// CanOpenError value naming the interface and the step that failed (on a
// kernel without CAN, socket() fails with EAFNOSUPPORT and the message says
// so).  Once open, frames are read through transport() without allocating.
#pragma once

#include <linux/can/error.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "wtim/drivers/fd_transport.hpp"

namespace wtim::drivers {

/// A receive filter: a frame passes if (frame_id & mask) == (id & mask).
/// Same semantics as `struct can_filter`; `extended` selects 29-bit ids.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
};

struct CanSocketOptions {
  std::string interface_name = "can0";
  /// Empty: receive everything.  Otherwise only frames matching one filter.
  std::vector<CanFilter> filters;
  /// Error classes to receive as error frames; bus-off, error-passive/warning
  /// (controller problems) and restarts by default, because the node must
  /// report them.  CAN_ERR_BUSERROR is left out: it can flood the socket.
  std::uint32_t error_mask = CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED | CAN_ERR_TX_TIMEOUT;
  bool enable_fd = true;             ///< use CAN FD when the interface's MTU allows it
  bool receive_own_messages = false;  ///< CAN_RAW_RECV_OWN_MSGS
  bool kernel_timestamps = true;      ///< SO_TIMESTAMPING / SO_TIMESTAMPNS
  /// SO_RCVBUF [bytes]: how much the kernel queues while the reader is not
  /// scheduled (a burst after a stall, a flooded bus); 0 keeps the kernel's
  /// default.  Beyond net.core.rmem_max only with CAP_NET_ADMIN (SO_RCVBUFFORCE).  What still overflows is counted (TransportCounters::kernel_drops).
  int receive_buffer_bytes = 0;
};

/// The step of CanSocket::open that failed.
enum class CanOpenStep : std::uint8_t {
  kBadInterfaceName,  ///< empty or longer than IFNAMSIZ-1
  kSocket,            ///< socket(PF_CAN, SOCK_RAW, CAN_RAW)
  kInterfaceIndex,    ///< no such interface (SIOCGIFINDEX)
  kFilters,           ///< CAN_RAW_FILTER
  kErrorMask,         ///< CAN_RAW_ERR_FILTER
  kOptions,           ///< other socket options (CAN_RAW_RECV_OWN_MSGS, SO_RCVBUF, SO_RXQ_OVFL)
  kBind,              ///< bind(AF_CAN)
};

struct CanOpenError {
  CanOpenStep step = CanOpenStep::kSocket;
  int sys_errno = 0;
  std::string interface_name;

  /// One line for a human: what failed, on which interface, why, and a hint.
  std::string message() const;
};

class CanSocket {
 public:
  /// Opens, configures and binds.  On failure returns std::nullopt and fills
  /// `error`; never throws for system errors.
  static std::optional<CanSocket> open(const CanSocketOptions& options, CanOpenError& error);

  FdTransport& transport() { return transport_; }
  const std::string& interface_name() const { return interface_name_; }
  bool fd_enabled() const { return transport_.fd_frames_enabled(); }

 private:
  CanSocket(FdTransport transport, std::string interface_name)
      : transport_(std::move(transport)), interface_name_(std::move(interface_name)) {}

  FdTransport transport_;
  std::string interface_name_;
};

}  // namespace wtim::drivers
