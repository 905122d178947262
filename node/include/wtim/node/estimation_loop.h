// The estimation side of the node: wheel measurements and robot inputs in,
// LCM messages out.  One thread owns it (the node's main loop or a replay);
// it never touches CAN.  Time comes from the caller (`now_s`), so a replay
// runs the same logic at recorded time.
//
//   measurement -> sample (slip, load, channels) -> block mean -> OnlineEstimator::push
//   WTIM_WHEEL_STATE: every block mean, and every sample that could not be used
//   tick: watchdog, solve when due, classify, publish at the configured rates
//   after each solve: the feed-forward tabulated for the fast path (fast_path.h),
//   which runs here, on each measurement, unless a FastPathThread has it
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include "wtim/equilibrium.h"
#include "wtim/estimator/classifier.h"
#include "wtim/estimator/online_estimator.h"
#include "wtim/estimator/soil_library.h"
#include "wtim/node/can_front_end.h"
#include "wtim/node/fast_path.h"
#include "wtim/node/feed_forward_tabulator.h"
#include "wtim/node/messages.h"
#include "wtim/node/node_config.h"
#include "wtim/node/robot_inputs.h"
#include "wtim/node/sample_aligner.h"
#include "wtim/node/sample_averager.h"
#include "wtim/command_t.hpp"

namespace wtim::node {

/// Where the loop's messages go: LCM in the node, a recorder in tests.
class MessageSink {
 public:
  virtual ~MessageSink() = default;
  virtual void publish(const wheel_state_t& m) = 0;
  virtual void publish(const soil_estimate_t& m) = 0;
  virtual void publish(const traction_ff_t& m) = 0;
  virtual void publish(const health_t& m) = 0;
};

/// Per-wheel running statistics of the torque residual, for
/// QUALITY_WHEEL_DISAGREES and residual_rms_Nm: a plain mean over a wheel's
/// first kSamples residuals, then an exponential one of that memory.
struct ResidualTracker {
  static constexpr double kSamples = 50.0;  ///< effective memory of the running means
  /// Fewest residuals of a wheel before it is tested at all.
  static constexpr double kMinSamples = 10.0;
  std::array<double, drivers::kMaxWheels> mean_Nm{};
  std::array<double, drivers::kMaxWheels> mean_sq_Nm2{};
  /// Running mean of r_t r_(t-1): with the others, the residuals' lag-1
  /// autocorrelation, which widens the standard error of a running mean.
  std::array<double, drivers::kMaxWheels> lag_product_Nm2{};
  std::array<double, drivers::kMaxWheels> last_Nm{};
  std::array<double, drivers::kMaxWheels> count{};
  void add(std::size_t wheel, double residual_Nm);
  bool seen(std::size_t wheel) const { return count[wheel] > 0.0; }
  double rms_Nm(std::size_t num_wheels) const;
  /// Bit w set: wheel w's mean residual stands out from the fleet's by more
  /// than kDisagreeSigmas standard errors of that mean, from the wheel's own
  /// scatter (the wheels' noise differs with their load) and its lag-1
  /// autocorrelation (consecutive block means share their misfit).
  std::int32_t disagreeing_wheels(std::size_t num_wheels) const;
  /// The long-run variance factor (1 + rho) / (1 - rho) of wheel w's
  /// residuals, rho their lag-1 autocorrelation clipped to [0, kMaxLagCorrelation].
  double long_run_factor(std::size_t wheel) const;
  /// The samples behind wheel w's running mean: its count, then (2N - 1) for
  /// the exponential mean of memory N, whose variance is sigma^2 / that.
  double effective_samples(std::size_t wheel) const {
    return count[wheel] < kSamples ? count[wheel] : 2.0 * kSamples - 1.0;
  }
  static constexpr double kMaxLagCorrelation = 0.95;
  bool wheel_disagrees(std::size_t num_wheels) const { return disagreeing_wheels(num_wheels) != 0; }
  void reset() { *this = ResidualTracker{}; }
};

class EstimationLoop {
 public:
  /// Sets up the estimator and loads the soil library.  False with `error`.
  bool init(const NodeConfig& config, MessageSink* sink, std::string* error);

  RobotInputs& inputs() { return *inputs_; }
  void on_command(const command_t& c);
  /// An input message that could not be decoded (counted in input_rejects).
  void refuse_input() { ++refused_inputs_; }
  /// One wheel measurement from the CAN side.
  void on_measurement(const drivers::WheelMeasurement& m);
  /// Watchdog, a solve when due, and the periodic messages.
  void tick(double now_s, const CanStats& can);
  /// Publishes what is pending (an estimate, the health) at shutdown.
  void flush(double now_s, const CanStats& can);

  /// The fast path's inputs: the live node hands them to its FastPathThread
  /// and calls feed_forward_on_thread(); otherwise (a replay, tests) the
  /// fast path runs here, on each measurement, publishing through the sink.
  FeedForwardInputs& feed_forward_inputs() { return *ff_inputs_; }
  /// Also moves the table's build to a thread of its own (feed_forward_tabulator.h).
  void feed_forward_on_thread();
  const FeedForwardPath& feed_forward_path() const { return *ff_path_; }
  double feed_forward_table_build_s() const;  ///< the last tabulation's time

  NodeCounters& counters() { return counters_; }
  const estimator::OnlineEstimator& estimator() const { return estimator_; }
  std::int64_t soil_estimates_published() const { return soil_sequence_; }
  void set_cpu_load(double load) { cpu_load_ = load; }
  void set_bus_open(bool open) { bus_open_ = open; }

 private:
  void update_watchdog(double now_s, const CanStats& can);
  void solve();
  void publish_estimate(double now_s);
  void tabulate_feed_forward();
  void update_feed_forward_inputs(double now_s);
  bool set_target_slip(const command_t& c);
  void publish_health(double now_s, const CanStats& can);
  void update_frame_rates(double now_s, const CanStats& can);
  bool any_wheel_stale() const;
  /// The model's prediction for a usable sample `s` at the current estimate,
  /// with the torque's σ as the fit weighs it.  publish_wheel_state calls it
  /// for usable samples only: a Jet pass and a solve per raw sample the node
  /// could not use held the loop for 2 s under TCG (HIL scenario 5).
  SamplePrediction predict(const WheelSample& s);
  void publish_wheel_state(const WheelSample& s);
  /// Builds the measurements whose ground speed has come (SampleAligner).
  void release_aligned(double now_s);
  void process(const drivers::WheelMeasurement& m);
  Params<double> current_params() const;
  std::int8_t estimator_status() const;
  std::int32_t terrain_class_number(const std::string& id) const;
  bool restart_from_class(std::int32_t class_number, double confidence);

  const NodeConfig* config_ = nullptr;
  MessageSink* sink_ = nullptr;
  estimator::OnlineEstimator estimator_;
  std::unique_ptr<RobotInputs> inputs_;
  std::optional<estimator::SoilLibrary> library_;
  estimator::Classification terrain_;
  NodeCounters counters_;
  ResidualTracker residuals_;
  /// Wheels with a sample in the estimator since the last restart (a reset
  /// or a detected change): soil_estimate_t.wheels_used.  Not the residual
  /// tracker's, which starts only with the first estimate.
  std::array<bool, drivers::kMaxWheels> wheel_fused_{};
  SampleAligner aligner_;
  std::array<SampleAverager, drivers::kMaxWheels> averagers_{};
  std::array<bool, drivers::kMaxWheels> stale_{};
  std::array<double, drivers::kMaxWheels> healthy_since_s_{};
  std::array<std::uint64_t, drivers::kMaxWheels> stale_events_{};
  std::array<std::uint64_t, drivers::kMaxWheels> frames_at_last_health_{};
  std::array<std::int64_t, drivers::kMaxWheels> stamp_at_last_health_ns_{};
  std::array<double, drivers::kMaxWheels> frame_rate_hz_{};
  std::array<double, drivers::kMaxWheels> warm_sinkage_m_{};
  std::array<std::int64_t, drivers::kMaxWheels> wheel_sequence_{};
  std::int64_t soil_sequence_ = 0, health_sequence_ = 0;
  double last_estimate_pub_s_ = -1e300, last_health_pub_s_ = -1e300;
  std::unique_ptr<FeedForwardInputs> ff_inputs_;
  std::unique_ptr<FeedForwardPath> ff_path_;  ///< used here unless ff_on_thread_
  std::unique_ptr<FeedForwardTabulator> tabulator_;  ///< live only; after ff_inputs_, so destroyed before it
  bool ff_on_thread_ = false;
  bool table_due_ = false;  ///< a solve gave a new estimate: tabulate it
  double ff_table_build_s_ = 0.0;
  double newest_sample_s_ = 0.0;
  /// newest_sample_s_ when the pending estimate was solved: samples pushed
  /// between its solve and its publication are not in it.
  double solved_newest_sample_s_ = 0.0;
  bool estimate_pending_ = false;
  bool reset_flag_ = false;
  /// A soil boundary that one axle has crossed reaches the others after the
  /// wheelbase: until the vehicle has travelled it since the last detected
  /// change, the window may hold two soils under different axles, which a
  /// single soil can fit well (the MuJoCo rover: c 3.3 kPa, phi 19.6 deg at
  /// chi2/dof 1, with the front axle on 1.6 kPa / 30 deg and the rear on
  /// 0.8 kPa / 37.2 deg), so no estimate is called converged.
  double change_at_distance_m_ = -1e300;
  double wheelbase_m_ = 0.0;
  /// The same boundary, for the window: after a detected change it holds
  /// the axles behind the leading one on the old soil, until the vehicle has
  /// travelled the wheelbase.  Then the window restarts from that moment
  /// (OnlineEstimator::restart_from, published as QUALITY_RESET), so that it
  /// holds one soil under every axle.  Without it the mix stayed until its
  /// samples aged out, and the rear axle's own crossing came while the
  /// detector was still re-arming: 9 estimates of the rover's soil-step
  /// replay were called converged outside both soils' bounds.  Keeping the
  /// front axle's samples and dropping only the rear's was tried: one load
  /// level leaves c and phi to trade off, and that window was called
  /// converged 3 sigma off in phi.  Infinite: nothing due.
  double trailing_restart_at_m_ = std::numeric_limits<double>::infinity();
  void restart_behind_trailing_axle(double time_s);
  /// What every restart of the window resets here: the residual means, the
  /// wheels used, and the next estimate's QUALITY_RESET.
  void window_restarted();
  std::int32_t last_error_ = 0;
  double step_time_s_ = 0.0;
  double cpu_load_ = 0.0;
  bool bus_open_ = true;
  std::uint64_t refused_inputs_ = 0;  ///< undecodable inputs and refused commands
};

}  // namespace wtim::node
