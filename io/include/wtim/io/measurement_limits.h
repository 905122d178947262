// Physical ranges per channel of a measurement row (issue 14, item 5): one
// absurd cell, a drawbar pull of 1e10 or FLT_MAX (a sensor sentinel), once
// dominated a fit's cost and stopped it at its start.  The defaults are ranges
// no wheel leaves; a config's [limits] table narrows or widens them.
#pragma once

#include <array>
#include <string>

#include "wtim/io/measurement_csv.h"

namespace wtim {

struct MeasurementLimits {
  /// |value| at most, by Channel (drawbar_N, lateral_N, torque_Nm); the
  /// sinkage's is max_sinkage_radii x the wheel radius.  Defaults: the
  /// channel table (channels.h).
  std::array<double, kNumChannels> max_abs{channel_info(Channel::kDrawbar).default_max_abs,
                                           channel_info(Channel::kLateral).default_max_abs,
                                           channel_info(Channel::kTorque).default_max_abs, 0.0};
  double max_sinkage_radii = channel_info(Channel::kSinkage).default_max_abs;
  double max_load_N = 1e6;
  /// A stated sigma at least this, in its channel's units (1 nN, 1 nN m,
  /// 1 nm), finer than any sensor: a sigma of 1e-300 gave a null sigma in the
  /// fit's report.  At most the channel's limit.
  double min_sigma = 1e-9;
};

/// Moves every row of `table` outside `limits` to table->rejected, with its
/// line, the column and the value.
void apply_limits(const MeasurementLimits& limits, double wheel_radius_m, const std::string& source_name,
                  MeasurementTable* table);

}  // namespace wtim
