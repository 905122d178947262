#include "wtim/drivers/fd_transport.hpp"

#include <fcntl.h>
#include <linux/errqueue.h>
#include <linux/net_tstamp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "wtim/drivers/raw_frame.hpp"

namespace wtim::drivers {

namespace {

constexpr std::int64_t kNanosecondsPerSecond = 1000000000;

// Room for one SCM_TIMESTAMPING (3 timespecs) or one SCM_TIMESTAMPNS
// control message; sized at compile time so that read() never allocates.
constexpr std::size_t kControlBytes = CMSG_SPACE(sizeof(struct scm_timestamping)) + CMSG_SPACE(sizeof(struct timespec)) +
                                      CMSG_SPACE(sizeof(std::uint32_t));

std::int64_t to_ns(const struct timespec& ts) {
  return static_cast<std::int64_t>(ts.tv_sec) * kNanosecondsPerSecond + ts.tv_nsec;
}

bool is_zero(const struct timespec& ts) { return ts.tv_sec == 0 && ts.tv_nsec == 0; }

std::int64_t realtime_now_ns() {
  struct timespec ts;
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return to_ns(ts);
}

// Picks the best stamp from the control messages: the controller's raw
// hardware stamp if present, the kernel's software stamp otherwise; and the
// kernel's drop count (SO_RXQ_OVFL), when it sent one.
void read_control(struct msghdr& msg, CanFrame& out, TransportCounters& counters) {
  std::int64_t hardware_ns = 0;
  std::int64_t software_ns = 0;
  for (struct cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPING) {
      struct scm_timestamping stamps;
      std::memcpy(&stamps, CMSG_DATA(c), sizeof(stamps));
      if (!is_zero(stamps.ts[2])) hardware_ns = to_ns(stamps.ts[2]);
      if (!is_zero(stamps.ts[0])) software_ns = to_ns(stamps.ts[0]);
    } else if (c->cmsg_type == SCM_TIMESTAMPNS) {
      struct timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      if (!is_zero(ts)) software_ns = to_ns(ts);
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;  // the kernel's 32-bit running total
      std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
      counters.kernel_drops = drops;
    }
  }
  if (hardware_ns != 0) {
    out.timestamp_ns = hardware_ns;
    out.timestamp_source = TimestampSource::kKernelHardware;
  } else if (software_ns != 0) {
    out.timestamp_ns = software_ns;
    out.timestamp_source = TimestampSource::kKernelSoftware;
  } else {
    out.timestamp_source = TimestampSource::kNone;
  }
}

}  // namespace

FdTransport::FdTransport(UniqueFd fd, bool fd_frames) : fd_(std::move(fd)), fd_frames_(fd_frames) {
  if (fd_.valid()) {
    const int flags = ::fcntl(fd_.get(), F_GETFL, 0);
    if (flags >= 0) ::fcntl(fd_.get(), F_SETFL, flags | O_NONBLOCK);
  }
}

bool FdTransport::enable_drop_count() {
  const int on = 1;
  return ::setsockopt(fd_.get(), SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) == 0;
}

TimestampSupport FdTransport::enable_kernel_timestamps() {
  const int timestamping = SOF_TIMESTAMPING_RX_HARDWARE | SOF_TIMESTAMPING_RAW_HARDWARE |
                           SOF_TIMESTAMPING_RX_SOFTWARE | SOF_TIMESTAMPING_SOFTWARE;
  timestamp_support_.timestamping =
      ::setsockopt(fd_.get(), SOL_SOCKET, SO_TIMESTAMPING, &timestamping, sizeof(timestamping)) == 0;
  const int on = 1;
  timestamp_support_.timestamp_ns = ::setsockopt(fd_.get(), SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) == 0;
  return timestamp_support_;
}

ReadResult FdTransport::read(CanFrame& out) {
  // One byte more than the largest frame, so that an oversized message is
  // seen as such even where MSG_TRUNC is not reported.
  alignas(8) std::uint8_t buffer[kMaxRawFrameBytes + 1];
  alignas(struct cmsghdr) std::uint8_t control[kControlBytes];
  struct iovec iov;
  iov.iov_base = buffer;
  iov.iov_len = sizeof(buffer);
  struct msghdr msg;
  std::memset(&msg, 0, sizeof(msg));
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);

  const ssize_t n = ::recvmsg(fd_.get(), &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return {ReadStatus::kWouldBlock, 0};
    ++counters_.read_errors;
    return {ReadStatus::kSystemError, errno};
  }
  if (n == 0) return {ReadStatus::kClosed, 0};
  const auto size = static_cast<std::size_t>(n);
  if ((msg.msg_flags & MSG_TRUNC) != 0 || size > kMaxRawFrameBytes) {
    ++counters_.truncated;
    return {ReadStatus::kTruncated, 0};
  }
  const RawFrameStatus raw = frame_from_raw(buffer, size, out);
  if (raw == RawFrameStatus::kBadSize) {
    ++counters_.bad_size;
    return {ReadStatus::kBadSize, 0};
  }
  if (raw != RawFrameStatus::kOk) {
    ++counters_.malformed;
    return {ReadStatus::kMalformed, 0};
  }
  read_control(msg, out, counters_);
  if (out.timestamp_source == TimestampSource::kNone) {
    out.timestamp_ns = realtime_now_ns();
    out.timestamp_source = TimestampSource::kUserspace;
  }
  ++counters_.frames_read;
  return {ReadStatus::kFrame, 0};
}

WriteResult FdTransport::write(const CanFrame& frame) {
  if (frame.fd && !fd_frames_) return {WriteStatus::kFdNotEnabled, 0};
  alignas(8) std::uint8_t buffer[kMaxRawFrameBytes];
  std::size_t size = 0;
  if (frame_to_raw(frame, buffer, size) != RawFrameStatus::kOk) return {WriteStatus::kNotWellFormed, 0};
  // MSG_NOSIGNAL: a closed socketpair peer must be an error value, not SIGPIPE.
  const ssize_t n = ::send(fd_.get(), buffer, size, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n < 0) {
    // ENOBUFS is how a CAN socket says its TX queue is full.
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
      ++counters_.write_would_block;
      return {WriteStatus::kWouldBlock, errno};
    }
    ++counters_.write_errors;
    return {WriteStatus::kSystemError, errno};
  }
  if (static_cast<std::size_t>(n) != size) {
    ++counters_.write_errors;
    return {WriteStatus::kShortWrite, 0};
  }
  ++counters_.frames_written;
  return {WriteStatus::kOk, 0};
}

bool FdTransport::wait_readable(int timeout_ms) const {
  struct pollfd pfd;
  pfd.fd = fd_.get();
  pfd.events = POLLIN;
  pfd.revents = 0;
  const int ready = ::poll(&pfd, 1, timeout_ms);
  return ready > 0 && (pfd.revents & POLLIN) != 0;
}

bool make_seqpacket_pair(UniqueFd& a, UniqueFd& b, int& sys_errno) {
  int fds[2] = {-1, -1};
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) {
    sys_errno = errno;
    return false;
  }
  a.reset(fds[0]);
  b.reset(fds[1]);
  sys_errno = 0;
  return true;
}

}  // namespace wtim::drivers
