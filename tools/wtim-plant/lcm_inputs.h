// The plant's robot inputs published as the LCM messages the node reads:
// WTIM_GROUND_SPEED, and WTIM_DRAWBAR and WTIM_SINKAGE per wheel where the
// plant has that sensor, built by the one builder (wtim::sim::plant_messages)
// under the one table of channel names (wtim/lcm_inputs/channels.h).
#pragma once

#include <cstdint>

#include <lcm/lcm-cpp.hpp>

#include "wtim/plant/plant_config.h"
#include "wtim/plant/robot_inputs.h"

namespace wtim::plant_tool {

struct PublishCounters {
  std::uint64_t ground_speed = 0, drawbar = 0, sinkage = 0, failures = 0;
};

/// Publishes every input message of one instant.
void publish_inputs(lcm::LCM& lcm, const plant::RobotInputs& in, const plant::PlantConfig& config,
                    PublishCounters* counters);

}  // namespace wtim::plant_tool
