// The simulated plant's sensor readings as the node's LCM input messages,
// through the one builder (wtim/lcm_inputs/input_messages.h): the plant's
// wheel i is the robot's wheel config.wheels[i].wheel_index.  Used by
// `wtim-node --sim` (in process) and by `wtim-plant` (on LCM).
#pragma once

#include <vector>

#include "wtim/lcm_inputs/input_messages.h"
#include "wtim/plant/plant_config.h"
#include "wtim/plant/robot_inputs.h"

namespace wtim::sim {

struct PlantMessages {
  ground_speed_t ground_speed{};
  std::vector<drawbar_t> drawbar;  ///< the wheels with a drawbar sensor
  std::vector<sinkage_t> sinkage;  ///< the wheels with a sinkage sensor
};

PlantMessages plant_messages(const plant::RobotInputs& in, const plant::PlantConfig& config);

}  // namespace wtim::sim
