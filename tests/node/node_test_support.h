// Shared fixtures of the node tests: the built-in sim config, and configs
// made from it with one key changed.
#pragma once

#include <string>

#include "wtim/node/node_config.h"

namespace wtim::node::test {

inline std::string sim_config_path() { return std::string(WTIM_SOURCE_DIR) + "/data/node/sim.toml"; }

/// The sim config, read from its file.
inline NodeConfig sim_config() { return load_node_config(sim_config_path()); }

/// The plant of the sim config's [sim] table (wtim::sim reads it).
std::string sim_plant_path();

/// The sim config's text with `from` replaced by `to` (which must occur).
std::string sim_config_text_with(const std::string& from, const std::string& to);

/// Reads a config text as if it were data/node/sim.toml.
NodeConfig config_from_text(const std::string& text);

/// A robot with a mirrored left side (wheels 0 and 2, direction -1) and two
/// drivetrains, the front's (the sim's) and a rear one of another gear
/// ratio, torque constant and efficiency:
///  - the node config: data/node/sim.toml with wheels.direction,
///    wheels.drivetrain and [drivetrains.front|rear];
///  - the plant that matches it: data/plant/rover4_rear_heavy.toml with the
///    same per-wheel hardware, written to `plant_path`.
std::string mirrored_mixed_node_text();
void write_mirrored_mixed_plant(const std::string& plant_path);
constexpr double kRearGearRatio = 32.0;
constexpr double kRearTorqueConstant_Nm_per_A = 0.05;
constexpr double kRearEfficiency = 0.8;

}  // namespace wtim::node::test
