// The plant's robot inputs as the LCM messages the node reads:
// WTIM_GROUND_SPEED (ground_speed_t), WTIM_DRAWBAR (drawbar_t, per wheel)
// and WTIM_SINKAGE (sinkage_t, per wheel), the optional ones only when the
// plant has that sensor.
#pragma once

#include <cstdint>

#include <lcm/lcm-cpp.hpp>

#include "wtim/drawbar_t.hpp"
#include "wtim/ground_speed_t.hpp"
#include "wtim/plant/robot_inputs.h"
#include "wtim/sinkage_t.hpp"

namespace wtim::plant_tool {

inline constexpr const char* kGroundSpeedChannel = "WTIM_GROUND_SPEED";
inline constexpr const char* kDrawbarChannel = "WTIM_DRAWBAR";
inline constexpr const char* kSinkageChannel = "WTIM_SINKAGE";

wtim::ground_speed_t ground_speed_message(const plant::RobotInputs& in);
wtim::drawbar_t drawbar_message(const plant::RobotInputs& in, std::size_t wheel, std::uint8_t wheel_index);
wtim::sinkage_t sinkage_message(const plant::RobotInputs& in, std::size_t wheel, std::uint8_t wheel_index);

struct PublishCounters {
  std::uint64_t ground_speed = 0, drawbar = 0, sinkage = 0, failures = 0;
};

/// Publishes every input message of one instant.
void publish_inputs(lcm::LCM& lcm, const plant::RobotInputs& in, const plant::PlantConfig& config,
                    PublishCounters* counters);

}  // namespace wtim::plant_tool
