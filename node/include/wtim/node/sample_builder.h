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
  /// True when `fit` may go to the estimator (aligned, not stale).
  bool usable() const { return (flags & (kFlagStale | kFlagMisaligned)) == 0; }
};

/// Builds the sample of `m` at its own time.  Never fails: a sample that
/// cannot be used says why in `flags`.
WheelSample build_sample(const drivers::WheelMeasurement& m, const RobotInputs& inputs, const NodeConfig& config,
                         bool wheel_stale);

}  // namespace wtim::node
