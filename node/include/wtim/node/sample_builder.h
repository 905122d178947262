// One wheel's CAN measurement plus the aligned non-CAN inputs becomes one
// estimator sample: slip from the wheel speed and the ground speed (eq 20),
// slip angle from the wheel-centre velocity, the load, and every measured
// channel with its sigma.  Pure function of its inputs; no allocation.
#pragma once

#include <cstdint>

#include "wtim/drivers/wheel_measurement.hpp"
#include "wtim/estimator/fit_sample.h"
#include "wtim/node/node_config.h"
#include "wtim/node/robot_inputs.h"

namespace wtim::node {

/// wheel_state_t's FLAG_* bits, for the reasons a sample is not used.
enum SampleFlag : std::int32_t {
  kFlagStale = 1,
  kFlagMisaligned = 2,
  kFlagNotInContact = 4,
  kFlagModelFailed = 8,
  kFlagLoadFromConfig = 16,
};

struct WheelSample {
  estimator::FitSample fit;
  drivers::WheelMeasurement measurement;
  WheelVelocity velocity;
  std::int32_t flags = 0;
  double load_sigma_N = 0.0;     ///< WTIM_WHEEL_LOAD's sigma, 0 when unknown or from the config
  int block_samples = 1;         ///< CAN samples in this (block mean) sample
  int block_speed_messages = 1;  ///< distinct ground-speed messages they came from
  double load_message_time_s = -1e300;  ///< the WTIM_WHEEL_LOAD message its load came from
  int block_load_messages = 1;          ///< distinct load messages they came from
  double pitch_rate_sigma_rad_s = 0.0;  ///< WTIM_BODY_RATE's sigma when its pitch rate was added for slip; else 0
  /// True when `fit` may go to the estimator (aligned, not stale).
  bool usable() const { return (flags & (kFlagStale | kFlagMisaligned)) == 0; }
};

/// Builds the sample of `m` at its own time.  Never fails: a sample that
/// cannot be used says why in `flags`.  Its input noise is left to
/// set_input_noise, which the estimation loop runs on each block mean.
WheelSample build_sample(const drivers::WheelMeasurement& m, const RobotInputs& inputs, const NodeConfig& config,
                         bool wheel_stale);

/// The inputs' noise of a sample or block mean (issue 16), into
/// s->fit.input_sigma:
/// - slip through eq 20 from the ground speed's sigma (the message's, else
///   [noise] ground_speed_std_m_s), divided by the square root of the
///   distinct messages in the block, and the encoder's ([noise]
///   omega_std_rad_s), white per CAN sample; else [noise] slip_std;
/// - the slip angle from the same velocity sigma;
/// - the load from WTIM_WHEEL_LOAD's sigma over the square root of the
///   distinct messages in the block (a held message is one error for the
///   samples that hold it), else [noise] load_std_N (a static split's error is
///   one for the whole block).
void set_input_noise(const NodeConfig& config, WheelSample* s);

}  // namespace wtim::node
