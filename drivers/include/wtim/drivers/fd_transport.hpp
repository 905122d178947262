// The transport seam: frames in and out of a file descriptor.
//
// A CAN_RAW socket and one end of `socketpair(AF_UNIX, SOCK_SEQPACKET)` both
// deliver one frame per message as the kernel's 16- or 72-byte layout, so the
// same read path (recvmsg, size check, timestamp cmsg, raw decode) serves the
// real bus and the tests.  Reads never block and never allocate.
#pragma once

#include <cstdint>

#include "wtim/drivers/can_frame.hpp"
#include "wtim/drivers/unique_fd.hpp"

namespace wtim::drivers {

enum class ReadStatus : std::uint8_t {
  kFrame = 0,     ///< `out` holds a frame
  kWouldBlock,    ///< nothing pending (EAGAIN)
  kClosed,        ///< the peer closed (0 bytes on a socketpair)
  kBadSize,       ///< a message that is neither a classic nor an FD frame
  kTruncated,     ///< a message longer than an FD frame (MSG_TRUNC)
  kMalformed,     ///< len beyond its kind, or contradicting flags (RTR on an FD frame)
  kSystemError,   ///< recvmsg failed; see `sys_errno`
};

enum class WriteStatus : std::uint8_t {
  kOk = 0,
  kWouldBlock,     ///< the send buffer is full (EAGAIN/ENOBUFS): count and drop
  kNotWellFormed,  ///< the frame's fields contradict each other
  kFdNotEnabled,   ///< an FD frame on a transport without CAN FD
  kShortWrite,     ///< the kernel took fewer bytes than the frame
  kSystemError,    ///< send failed; see `sys_errno`
};

struct ReadResult {
  ReadStatus status = ReadStatus::kWouldBlock;
  int sys_errno = 0;
};

struct WriteResult {
  WriteStatus status = WriteStatus::kOk;
  int sys_errno = 0;
};

/// Counters of everything the transport refused or could not deliver.
struct TransportCounters {
  std::uint64_t frames_read = 0;
  std::uint64_t frames_written = 0;
  std::uint64_t bad_size = 0;
  std::uint64_t truncated = 0;
  std::uint64_t malformed = 0;
  std::uint64_t read_errors = 0;
  std::uint64_t write_would_block = 0;
  std::uint64_t write_errors = 0;
  /// Frames the kernel dropped because the socket's receive queue was full
  /// (SO_RXQ_OVFL, a running total since the socket opened): lost before
  /// read() could see them, but counted.  The kernel stamps the total on
  /// each frame it queues, so drops show with the next frame read.
  std::uint64_t kernel_drops = 0;
};

/// Which kernel receive timestamp options an fd accepted.  Both are asked
/// for: SO_TIMESTAMPING can carry the controller's hardware stamp (CAN
/// drivers that have one), SO_TIMESTAMPNS gives the software stamp on every
/// socket family, AF_UNIX included, where SO_TIMESTAMPING stamps nothing.
struct TimestampSupport {
  bool timestamping = false;  ///< SO_TIMESTAMPING accepted (hardware + software)
  bool timestamp_ns = false;  ///< SO_TIMESTAMPNS accepted (software)

  bool any() const { return timestamping || timestamp_ns; }
};

class FdTransport {
 public:
  /// Takes ownership of `fd`; sets O_NONBLOCK.  `fd_frames` allows writing
  /// 72-byte FD frames (for a CAN socket: CAN_RAW_FD_FRAMES was accepted).
  explicit FdTransport(UniqueFd fd, bool fd_frames = true);

  /// Asks the kernel to stamp received messages (see TimestampSupport).
  /// read() then prefers a hardware stamp, then the kernel's software stamp,
  /// and falls back to CLOCK_REALTIME after recvmsg (kUserspace).
  TimestampSupport enable_kernel_timestamps();
  /// Asks the kernel for its receive-queue drop count with each frame
  /// (SO_RXQ_OVFL, into counters().kernel_drops); false if refused.
  bool enable_drop_count();

  /// Reads one pending frame without blocking.
  ReadResult read(CanFrame& out);

  /// Writes one frame without blocking.
  WriteResult write(const CanFrame& frame);

  /// Waits up to `timeout_ms` [ms] (-1: forever) for a frame to be readable.
  /// Returns false on timeout or error.  For a simple loop; a node with
  /// several fds polls `fd()` itself.
  bool wait_readable(int timeout_ms) const;

  int fd() const { return fd_.get(); }
  bool fd_frames_enabled() const { return fd_frames_; }
  TimestampSupport timestamp_support() const { return timestamp_support_; }
  const TransportCounters& counters() const { return counters_; }

 private:
  UniqueFd fd_;
  bool fd_frames_ = true;
  TimestampSupport timestamp_support_{};
  TransportCounters counters_{};
};

/// Creates a connected socketpair(AF_UNIX, SOCK_SEQPACKET): message
/// boundaries survive, so each end carries frames exactly like a CAN_RAW
/// socket.  The in-process bus for tests and the simulated plant.  Returns
/// false and the errno if the kernel refuses.
bool make_seqpacket_pair(UniqueFd& a, UniqueFd& b, int& sys_errno);

}  // namespace wtim::drivers
