// The [sim] table of a node config: what `wtim-node --sim` simulates.  Read
// here, by the sim target, from the same file as the node's own tables (the
// node delegates [sim] and knows no plant):
//   [sim] plant = "<path of a [plant] config>", relative to the node config
//         ground_speed = "plant" (default) | "lcm": "lcm" feeds the plant's
//         ground speed to nobody, so that the node takes WTIM_GROUND_SPEED from
//         LCM as on a robot (to test a ground-speed publisher end to end)
#pragma once

#include <string>

#include "wtim/config/config_reader.h"

namespace wtim::sim {

struct SimSettings {
  std::string plant_path;  ///< resolved against the node config's folder
  bool ground_speed_from_plant = true;
};

/// Reads [sim] of `r` (relative paths against `base_dir`); rejects unknown
/// keys of [sim], and a missing plant, naming the key.
SimSettings read_sim_settings(const ConfigReader& r, const std::string& base_dir);
/// The [sim] table of the node config file at `node_config_path`.
SimSettings load_sim_settings(const std::string& node_config_path);

}  // namespace wtim::sim
