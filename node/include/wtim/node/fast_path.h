// The feed-forward at the control rate (issue 17, item 5).  On every raw
// wheel measurement (100 Hz per wheel, not the 10 Hz block means), or at a
// configured rate up to 1 kHz, WTIM_TRACTION_FF for every wheel: optimal
// slip, maximum drawbar pull and the torque for that wheel's target slip,
// each with sigma, from the newest tabulated estimate (FeedForwardTable) at
// that wheel's newest load.  No solve, no lock, no allocation: the
// estimation thread tabulates after each estimate and hands the table over
// through a triple buffer, so a solve never delays the fast path.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>

#include <boost/lockfree/spsc_queue.hpp>

#include "wtim/drivers/wheel_measurement.hpp"
#include "wtim/estimator/feed_forward_table.h"
#include "wtim/node/latency_histogram.h"
#include "wtim/node/latest_value.h"
#include "wtim/node/node_config.h"
#include "wtim/command_t.hpp"
#include "wtim/traction_ff_t.hpp"

namespace wtim::node {

/// What the estimation thread hands the fast path: the newest table, and per
/// wheel the load and the commanded target slip.  Lock-free both ways.
class FeedForwardInputs {
 public:
  explicit FeedForwardInputs(const NodeConfig& config);
  LatestValue<estimator::FeedForwardTable>& table() { return table_; }
  void set_load_N(std::size_t wheel, double v) { load_N_[wheel].store(v, std::memory_order_relaxed); }
  double load_N(std::size_t wheel) const { return load_N_[wheel].load(std::memory_order_relaxed); }
  void set_target_slip(std::size_t wheel, double v) { target_slip_[wheel].store(v, std::memory_order_relaxed); }
  double target_slip(std::size_t wheel) const { return target_slip_[wheel].load(std::memory_order_relaxed); }

 private:
  LatestValue<estimator::FeedForwardTable> table_;
  std::array<std::atomic<double>, drivers::kMaxWheels> load_N_{};
  std::array<std::atomic<double>, drivers::kMaxWheels> target_slip_{};
};

/// COMMAND_SET_TARGET_SLIP into `inputs`: every one of the first num_wheels
/// targets in (-1, 1), num_wheels within the robot's; false (nothing
/// changed) otherwise.
bool apply_target_slip(const command_t& c, std::size_t num_wheels, FeedForwardInputs* inputs);

/// The grid the estimation thread tabulates over: [node] ff_table_* keys,
/// the load range by default half the lightest to 1.5 times the heaviest
/// static wheel load.
estimator::FeedForwardGrid feed_forward_grid(const NodeConfig& config);

/// The fast path's work, on one thread: a raw measurement in, a message out
/// when one is due.  Allocation-free.
class FeedForwardPath {
 public:
  FeedForwardPath(const NodeConfig& config, FeedForwardInputs* inputs);

  /// A raw measurement (its frame stamped at m.time_s), processed at `now_s`
  /// (the realtime clock; the log time in a replay).  True and `out` filled
  /// when a message is due: on every sample, or, with node.traction_ff_hz,
  /// when its period has passed.
  bool on_sample(const drivers::WheelMeasurement& m, double now_s, traction_ff_t* out);
  /// With node.traction_ff_hz: a message when its period has passed at `now_s`.
  bool on_clock(double now_s, traction_ff_t* out);
  /// When the next clocked message is due [s]; +inf on every sample, and
  /// before the first message (nothing to send until a table exists).
  double next_due_s() const;
  /// The message went out at `after_s`: its latency from the triggering frame.
  void published(const traction_ff_t& m, double after_s);

  const LatencyHistogram& latency() const { return latency_; }  ///< CAN frame -> published
  const LatencyHistogram& wakeup() const { return wakeup_; }    ///< CAN frame -> the fast path runs
  std::uint64_t messages() const { return sequence_; }
  std::uint64_t without_table() const { return without_table_; }  ///< samples before the first estimate

 private:
  /// The newest valid table from the estimation thread, or null before the first.
  const estimator::FeedForwardTable* newest_table();
  void make(const estimator::FeedForwardTable& table, double now_s, traction_ff_t* out);

  const NodeConfig* config_;
  FeedForwardInputs* inputs_;
  double period_s_ = 0.0;  ///< 0: a message per sample
  double last_s_ = -1e300;
  double newest_frame_s_ = 0.0;
  std::int64_t sequence_ = 0;
  std::uint64_t without_table_ = 0;
  LatencyHistogram latency_, wakeup_;
};

/// Where the fast path's messages go: its own LCM instance in the node
/// (liblcm is not shared across threads), a recorder in tests.
class FeedForwardSink {
 public:
  virtual ~FeedForwardSink() = default;
  /// False when the message could not be sent.
  virtual bool publish(const traction_ff_t& m) = 0;
  /// A descriptor the fast path polls for commands (-1: none), and what it
  /// calls when it is readable: target-slip commands reach the fast path
  /// without waiting for the estimation thread's solve.
  virtual int command_fd() const { return -1; }
  virtual void handle_commands() {}
};

/// What the fast path did, for the exit summary.
struct FastPathSummary {
  LatencyHistogram latency, wakeup;
  std::uint64_t messages = 0;
  std::uint64_t publish_failures = 0;
  std::uint64_t queue_overflows = 0;
  std::uint64_t without_table = 0;
};

/// The fast path on a thread of its own, fed by the CAN reader thread.
class FastPathThread {
 public:
  static constexpr const char* kThreadName = "wtim-ff";
  static constexpr std::size_t kQueueCapacity = 256;

  FastPathThread(const NodeConfig& config, FeedForwardInputs* inputs, FeedForwardSink* sink);
  ~FastPathThread();
  FastPathThread(const FastPathThread&) = delete;
  FastPathThread& operator=(const FastPathThread&) = delete;

  bool start();
  void stop();
  /// From the CAN reader thread: wait-free; a full queue drops and counts.
  void offer(const drivers::WheelMeasurement& m);
  /// After stop().
  FastPathSummary summary() const;
  /// The thread's native handle, for the real-time settings (0 before start).
  std::thread::native_handle_type handle() { return thread_.native_handle(); }

 private:
  void run();
  void send(const traction_ff_t& m);

  FeedForwardPath path_;
  FeedForwardSink* sink_;
  boost::lockfree::spsc_queue<drivers::WheelMeasurement, boost::lockfree::capacity<kQueueCapacity>> queue_;
  int wake_fd_ = -1;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> overflows_{0};
  std::uint64_t publish_failures_ = 0;
  std::thread thread_;
};

}  // namespace wtim::node
