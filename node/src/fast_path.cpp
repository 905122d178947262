#include "wtim/node/fast_path.h"

#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <limits>

#include "wtim/node/can_reader.h"
#include "wtim/node/robot_inputs.h"

namespace wtim::node {

namespace {
constexpr double kPollTimeout_s = 0.02;  ///< bounds the latency of stop()
/// The default load range of the table around the static loads: the load
/// transfer of a rover on a slope or braking moves a wheel's load by tens of
/// percent; beyond it the fast path says "not valid" rather than extrapolate.
constexpr double kLoadRangeBelow = 0.5, kLoadRangeAbove = 1.5;

double now_realtime_s() { return static_cast<double>(realtime_ns()) * 1e-9; }
}  // namespace

FeedForwardInputs::FeedForwardInputs(const NodeConfig& config) {
  for (std::size_t w = 0; w < drivers::kMaxWheels; ++w) {
    load_N_[w].store(config.static_load_N[w], std::memory_order_relaxed);
    target_slip_[w].store(config.feed_forward.target_slip, std::memory_order_relaxed);
  }
}

bool apply_target_slip(const command_t& c, std::size_t num_wheels, FeedForwardInputs* inputs) {
  if (c.command != command_t::COMMAND_SET_TARGET_SLIP || c.num_wheels < 1 ||
      static_cast<std::size_t>(c.num_wheels) > num_wheels) {
    return false;
  }
  for (int w = 0; w < c.num_wheels; ++w) {
    if (!(c.target_slip[w] > -1.0 && c.target_slip[w] < 1.0)) return false;
  }
  for (int w = 0; w < c.num_wheels; ++w) inputs->set_target_slip(static_cast<std::size_t>(w), c.target_slip[w]);
  return true;
}

estimator::FeedForwardGrid feed_forward_grid(const NodeConfig& config) {
  const FeedForwardSettings& ff = config.feed_forward;
  estimator::FeedForwardGrid g;
  g.loads = ff.table_loads;
  g.slips = ff.table_slips;
  g.slip_from = ff.slip_from;
  g.slip_to = ff.slip_to;
  if (ff.load_max_N > 0.0) {
    g.load_min_N = ff.load_min_N;
    g.load_max_N = ff.load_max_N;
  } else {
    const auto first = config.static_load_N.begin();
    const auto last = first + static_cast<std::ptrdiff_t>(std::max<std::size_t>(1, config.wheels.num_wheels));
    g.load_min_N = kLoadRangeBelow * *std::min_element(first, last);
    g.load_max_N = kLoadRangeAbove * *std::max_element(first, last);
  }
  return g;
}

FeedForwardPath::FeedForwardPath(const NodeConfig& config, FeedForwardInputs* inputs)
    : config_(&config),
      inputs_(inputs),
      period_s_(config.rates.traction_ff_hz > 0.0 ? 1.0 / config.rates.traction_ff_hz : 0.0) {}

bool FeedForwardPath::on_sample(const drivers::WheelMeasurement& m, double now_s, traction_ff_t* out) {
  wakeup_.add(std::max(0.0, now_s - m.time_s));
  newest_frame_s_ = std::max(newest_frame_s_, m.time_s);
  const estimator::FeedForwardTable* table = newest_table();
  if (table == nullptr) {
    ++without_table_;
    return false;
  }
  if (period_s_ > 0.0) return on_clock(now_s, out);
  make(*table, now_s, out);
  return true;
}

bool FeedForwardPath::on_clock(double now_s, traction_ff_t* out) {
  if (!(period_s_ > 0.0) || now_s - last_s_ < period_s_) return false;
  const estimator::FeedForwardTable* table = newest_table();
  if (table == nullptr) return false;
  make(*table, now_s, out);
  last_s_ = now_s;
  return true;
}

const estimator::FeedForwardTable* FeedForwardPath::newest_table() {
  inputs_->table().update();
  const bool usable = inputs_->table().has_value() && inputs_->table().front().valid();
  return usable ? &inputs_->table().front() : nullptr;
}

double FeedForwardPath::next_due_s() const {
  // Before the first message there is no table to send, and last_s_ + period
  // lies in the past: the thread's ppoll then had a zero timeout and spun
  // until the first table.  On the host that was the fast path's whole CPU
  // (0.9 s in 18 s); in the QEMU guest, with the first table seconds away,
  // it took an emulated CPU from the plant and the estimator.  The first
  // message goes out with the next sample, or after the poll's timeout.
  if (!(period_s_ > 0.0) || sequence_ == 0) return std::numeric_limits<double>::infinity();
  return last_s_ + period_s_;
}

void FeedForwardPath::make(const estimator::FeedForwardTable& table, double now_s, traction_ff_t* out) {
  *out = traction_ff_t{};
  out->utime = s_to_utime(now_s);
  out->sequence = sequence_++;
  out->soil_estimate_sequence = table.estimate_sequence;
  out->source_utime = s_to_utime(newest_frame_s_);
  out->num_wheels = static_cast<std::int8_t>(config_->wheels.num_wheels);
  for (std::size_t w = 0; w < config_->wheels.num_wheels; ++w) {
    const double load = inputs_->load_N(w);
    const double target = inputs_->target_slip(w);
    const estimator::FeedForwardPoint p = table.at(load, target);
    out->load_N[w] = load;
    out->target_slip[w] = target;
    out->valid[w] = p.valid;
    if (!p.valid) continue;
    out->optimal_slip[w] = p.optimal_slip.value;
    out->optimal_slip_sigma[w] = p.optimal_slip.sigma;
    out->max_drawbar_pull_N[w] = p.max_drawbar_N.value;
    out->max_drawbar_pull_sigma_N[w] = p.max_drawbar_N.sigma;
    out->torque_for_target_slip_Nm[w] = p.torque_Nm.value;
    out->torque_for_target_slip_sigma_Nm[w] = p.torque_Nm.sigma;
  }
}

void FeedForwardPath::published(const traction_ff_t& m, double after_s) {
  latency_.add(std::max(0.0, after_s - utime_to_s(m.source_utime)));
}

FastPathThread::FastPathThread(const NodeConfig& config, FeedForwardInputs* inputs, FeedForwardSink* sink)
    : path_(config, inputs), sink_(sink) {}

FastPathThread::~FastPathThread() {
  stop();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

bool FastPathThread::start() {
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) return false;
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return true;
}

void FastPathThread::stop() {
  if (!running_.exchange(false)) return;
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
}

void FastPathThread::offer(const drivers::WheelMeasurement& m) {
  if (!queue_.push(m)) {
    overflows_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
}

void FastPathThread::send(const traction_ff_t& m) {
  if (sink_->publish(m)) {
    path_.published(m, now_realtime_s());
  } else {
    ++publish_failures_;
  }
}

void FastPathThread::run() {
  pthread_setname_np(pthread_self(), kThreadName);
  pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {sink_->command_fd(), POLLIN, 0}};
  drivers::WheelMeasurement m;
  traction_ff_t out;
  while (running_.load(std::memory_order_relaxed)) {
    // Woken by a sample, a command, or the clock when messages are clocked (ppoll: sub-millisecond periods).
    const double wait_s = std::clamp(path_.next_due_s() - now_realtime_s(), 0.0, kPollTimeout_s);
    const timespec timeout{0, static_cast<long>(wait_s * 1e9)};
    if (::ppoll(fds, 2, &timeout, nullptr) > 0) {
      if (fds[0].revents & POLLIN) {
        std::uint64_t drained = 0;
        (void)!::read(wake_fd_, &drained, sizeof drained);
      }
      if (fds[1].revents & POLLIN) sink_->handle_commands();
    }
    while (queue_.pop(m)) {
      if (path_.on_sample(m, now_realtime_s(), &out)) send(out);
    }
    if (path_.on_clock(now_realtime_s(), &out)) send(out);
  }
}

FastPathSummary FastPathThread::summary() const {
  FastPathSummary s;
  s.latency = path_.latency();
  s.wakeup = path_.wakeup();
  s.messages = path_.messages();
  s.publish_failures = publish_failures_;
  s.queue_overflows = overflows_.load(std::memory_order_relaxed);
  s.without_table = path_.without_table();
  return s;
}

}  // namespace wtim::node
