// The node's outputs as LCM messages: pure conversions from the estimator's
// and the front end's state.  Sequence numbers and times are the caller's.
#pragma once

#include <array>
#include <cstdint>

#include "wtim/estimator/classifier.h"
#include "wtim/estimator/feed_forward.h"
#include "wtim/estimator/online_estimator.h"
#include "wtim/node/can_front_end.h"
#include "wtim/node/sample_builder.h"
#include "wtim/health_t.hpp"
#include "wtim/soil_estimate_t.hpp"
#include "wtim/traction_ff_t.hpp"
#include "wtim/wheel_state_t.hpp"

namespace wtim::node {

/// What the model predicts for one sample at the current estimate.
struct SamplePrediction {
  bool valid = false;
  /// False for a sample the node cannot use (stale, misaligned): it is sent
  /// without a prediction, which is not a model failure.
  bool attempted = true;
  ChannelPrediction<double> channels{};
  double entry_angle_rad = 0.0;
  double exit_angle_rad = 0.0;
  double torque_sigma_Nm = 0.0;  ///< the torque residual's sigma as the fit weighs it; 0 unknown
};

wheel_state_t make_wheel_state(const WheelSample& s, const SamplePrediction& p, std::int64_t sequence,
                               double now_s);

struct EstimateContext {
  const estimator::OnlineEstimate* estimate = nullptr;
  const estimator::FreeParameters* free = nullptr;
  const estimator::Classification* terrain = nullptr;
  std::int32_t terrain_class_id = -1;
  std::int32_t extra_quality_flags = 0;  ///< stale inputs, reset, wheel disagreement
  bool hold_converged = false;           ///< a detected change has not yet passed under every axle
  std::int32_t disagreeing_wheels = 0;   ///< bit w: wheel w disagrees
  std::int32_t wheels_used = 0;
  double residual_rms_Nm = 0.0;
  double newest_sample_s = 0.0;
};

soil_estimate_t make_soil_estimate(const EstimateContext& c, std::int64_t sequence, double now_s);

/// Health counters the node keeps beside the front end's.
struct NodeCounters {
  std::uint64_t transport_errors = 0;    ///< bad size, truncated, read errors
  std::uint64_t kernel_drops = 0;        ///< frames the socket's full receive queue lost (SO_RXQ_OVFL)
  std::uint64_t queue_overflows = 0;
  std::uint64_t misaligned_samples = 0;
  std::uint64_t stale_samples = 0;       ///< samples of a wheel the watchdog had flagged
  std::uint64_t input_rejects = 0;       ///< LCM input messages refused
  std::uint64_t gate_rejects = 0;        ///< samples the estimator's gate refused
  std::uint64_t samples_used = 0;        ///< pushed into the estimator
  std::uint64_t estimator_solves = 0;
  std::uint64_t changes_detected = 0;
  /// Window restarts once the last axle reached a detected change
  /// (estimation_loop.h); not in health_t, each is a QUALITY_RESET.
  std::uint64_t trailing_restarts = 0;
  // --replay only: what the logs held that could not be used, so far.
  std::uint64_t replay_malformed_lines = 0;
  std::uint64_t replay_frames_time_backwards = 0;
  std::uint64_t replay_time_jumps = 0;
  std::uint64_t replay_lcm_corrupt_events = 0;
};

struct HealthContext {
  const CanStats* can = nullptr;
  const NodeCounters* counters = nullptr;
  std::size_t num_wheels = 0;
  double now_s = 0.0;
  double wheel_stale_s = 0.0;
  std::int32_t stale_inputs = 0;
  std::int8_t estimator_status = health_t::ESTIMATOR_IDLE;
  std::int32_t estimator_last_error = 0;
  double estimator_step_time_s = 0.0;
  double cpu_load = 0.0;
  bool bus_open = true;
  /// Per wheel: watchdog trips so far, and the frame rate since the last health [Hz].
  const std::array<std::uint64_t, drivers::kMaxWheels>* stale_events = nullptr;
  const std::array<double, drivers::kMaxWheels>* frame_rate_hz = nullptr;
  double expected_frame_rate_hz = 0.0;  ///< [Hz] per wheel; 0: loss not known
};

health_t make_health(const HealthContext& c, std::int64_t sequence);

/// The fraction of a wheel's expected frames that did not arrive, in [0, 1];
/// -1 when the expected rate, or the rate (first message: rate_hz < 0), is not known.
double frame_loss(double rate_hz, double expected_hz);

/// True when the watchdog would flag `wheel` at `now_s`.
bool wheel_is_stale(const CanStats& can, std::size_t wheel, double now_s, double timeout_s);

}  // namespace wtim::node
