// The channels a sensor may measure and the model predicts, in one table:
// their measurement-CSV columns, units and the default physical limit that a
// row must respect before any fit sees it (a config's [limits] table narrows
// or widens it).  The model's prediction of them is ChannelPrediction
// (effects/effect.h); the CSV reader and the estimator index by Channel.
#pragma once

#include <array>

namespace wtim {

enum class Channel : int { kDrawbar = 0, kLateral, kTorque, kSinkage, kCount };
inline constexpr int kNumChannels = static_cast<int>(Channel::kCount);

struct ChannelInfo {
  Channel id;
  const char* column;      ///< the measurement CSV's column, also the [limits] key
  const char* std_column;  ///< its per-row sigma column
  const char* unit;        ///< of the column's values
  /// |value| at most by default, in `unit`; the sinkage's is in wheel radii (a
  /// sinkage up to 2 r is real: the shared CMU data has 27 rows beyond r,
  /// where the soil flows around the wheel); for the forces and the torque
  /// it is a range no wheel leaves, 100 kN and 100 kN m.
  double default_max_abs;
};

inline constexpr std::array<ChannelInfo, kNumChannels> kChannelInfo = {{
    {Channel::kDrawbar, "drawbar_N", "drawbar_std_N", "N", 1e5},
    {Channel::kLateral, "lateral_N", "lateral_std_N", "N", 1e5},
    {Channel::kTorque, "torque_Nm", "torque_std_Nm", "N m", 1e5},
    {Channel::kSinkage, "sinkage_m", "sinkage_std_m", "m", 2.0},  // 2 wheel radii
}};

constexpr const ChannelInfo& channel_info(Channel c) { return kChannelInfo[static_cast<int>(c)]; }

}  // namespace wtim
