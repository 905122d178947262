#include "wtim/node/can_reader.h"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <ctime>

#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/node/fast_path.h"

namespace wtim::node {

namespace {

constexpr int kPollTimeout_ms = 20;  ///< bounds the latency of stop() and of Iq requests

}  // namespace

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

CanReader::CanReader(const NodeConfig& config, drivers::FdTransport* transport)
    : config_(config), transport_(transport), front_end_(config) {}

CanReader::~CanReader() {
  stop();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

bool CanReader::start() {
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) return false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return true;
}

void CanReader::stop() {
  if (!running_.exchange(false)) return;
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
}

bool CanReader::send(const drivers::CanFrame& frame) {
  if (!outgoing_.push(frame)) return false;
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  return true;
}

void CanReader::run() {
  // Named for top -H, gdb and perf, and for the HIL malloc probe, which
  // watches the thread of this name from here on (tests/hil/support).
  pthread_setname_np(pthread_self(), kThreadName);
  pollfd fds[2] = {{transport_->fd(), POLLIN, 0}, {wake_fd_, POLLIN, 0}};
  while (running_.load(std::memory_order_relaxed)) {
    if (end_of_stream_) fds[0].fd = -1;  // poll ignores it: only stop() and send() wake us
    const int ready = ::poll(fds, 2, kPollTimeout_ms);
    if (ready > 0 && (fds[1].revents & POLLIN)) {
      std::uint64_t drained = 0;
      (void)!::read(wake_fd_, &drained, sizeof drained);
    }
    if (!end_of_stream_) read_pending();
    send_pending();
    request_iq(realtime_ns());
    publish_stats();
  }
}

void CanReader::read_pending() {
  drivers::CanFrame frame;
  drivers::WheelMeasurement m;
  for (;;) {
    const drivers::ReadResult r = transport_->read(frame);
    if (r.status == drivers::ReadStatus::kWouldBlock) return;
    if (r.status == drivers::ReadStatus::kClosed) {
      end_of_stream_ = true;
      return;
    }
    if (r.status != drivers::ReadStatus::kFrame) continue;  // counted by the transport
    if (!front_end_.handle(frame, m)) continue;
    if (fast_ != nullptr) fast_->offer(m);  // first: the feed-forward is what a controller waits for
    if (!measurements_.push(m)) ++overflows_;
  }
}

void CanReader::send_pending() {
  drivers::CanFrame frame;
  while (outgoing_.pop(frame)) {
    if (transport_->write(frame).status != drivers::WriteStatus::kOk) ++send_failures_;
  }
}

void CanReader::request_iq(std::int64_t now_ns) {
  if (config_.can.request_iq_hz <= 0.0 || config_.can.protocol != Protocol::kOdrive) return;
  if (now_ns < next_iq_request_ns_) return;
  next_iq_request_ns_ = now_ns + static_cast<std::int64_t>(1e9 / config_.can.request_iq_hz);
  for (std::size_t w = 0; w < config_.wheels.num_wheels; ++w) {
    const drivers::CanFrame rtr =
        drivers::odrive::encode_request(config_.wheels.wheels[w].node_id, drivers::odrive::Command::kGetIq);
    if (transport_->write(rtr).status != drivers::WriteStatus::kOk) ++send_failures_;
  }
}

void CanReader::publish_stats() {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  stats_copy_ = front_end_.stats();
  counters_copy_.transport = transport_->counters();
  counters_copy_.queue_overflows = overflows_;
  counters_copy_.send_failures = send_failures_;
  counters_copy_.end_of_stream = end_of_stream_;
}

CanStats CanReader::stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return stats_copy_;
}

ReaderCounters CanReader::counters() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  return counters_copy_;
}

}  // namespace wtim::node
