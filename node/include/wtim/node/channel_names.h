// The LCM channel names the node publishes and subscribes to: the defaults
// of lcm_inputs/channels.h (WTIM_SOIL_ESTIMATE, ...), each renamable in the
// config's [channels] table, e.g. to run two nodes on one bus or to fit a
// robot's own naming.  One row per channel.
#pragma once

#include <array>
#include <cstddef>
#include <string>

#include "wtim/config/config_reader.h"
#include "wtim/lcm_inputs/channels.h"

namespace wtim::node {

enum class LcmChannel : std::size_t {
  kWheelState,
  kSoilEstimate,
  kTractionFf,
  kHealth,
  kGroundSpeed,
  kWheelLoad,
  kAttitude,
  kBodyRate,
  kDrawbar,
  kSinkage,
  kCommand,
  kCount,
};

struct LcmChannelInfo {
  LcmChannel id;
  const char* key;           ///< its key in [channels]
  const char* default_name;  ///< lcm_inputs/channels.h
  bool input;                ///< the node subscribes to it (else publishes)
};

inline constexpr std::size_t kNumLcmChannels = static_cast<std::size_t>(LcmChannel::kCount);

inline constexpr std::array<LcmChannelInfo, kNumLcmChannels> kLcmChannelInfo = {{
    {LcmChannel::kWheelState, "wheel_state", channel::kWheelState, false},
    {LcmChannel::kSoilEstimate, "soil_estimate", channel::kSoilEstimate, false},
    {LcmChannel::kTractionFf, "traction_ff", channel::kTractionFf, false},
    {LcmChannel::kHealth, "health", channel::kHealth, false},
    {LcmChannel::kGroundSpeed, "ground_speed", channel::kGroundSpeed, true},
    {LcmChannel::kWheelLoad, "wheel_load", channel::kWheelLoad, true},
    {LcmChannel::kAttitude, "attitude", channel::kAttitude, true},
    {LcmChannel::kBodyRate, "body_rate", channel::kBodyRate, true},
    {LcmChannel::kDrawbar, "drawbar", channel::kDrawbar, true},
    {LcmChannel::kSinkage, "sinkage", channel::kSinkage, true},
    {LcmChannel::kCommand, "command", channel::kCommand, true},
}};

class ChannelNames {
 public:
  ChannelNames();  ///< the defaults
  const std::string& of(LcmChannel c) const { return names_[static_cast<std::size_t>(c)]; }
  void set(LcmChannel c, std::string name) { names_[static_cast<std::size_t>(c)] = std::move(name); }

 private:
  std::array<std::string, kNumLcmChannels> names_;
};

/// [channels] <key> = "NAME" for any of the rows above; a name must be
/// non-empty and used by one channel only.  Throws ConfigError naming the key.
ChannelNames read_channel_names(const ConfigReader& r);

}  // namespace wtim::node
