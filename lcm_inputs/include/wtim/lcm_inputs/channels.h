// The LCM channel names of the node's inputs and outputs, one table for the
// node, the plant tool, the vehicle's HIL logs and the tests.
#pragma once

namespace wtim::channel {

// outputs
inline constexpr const char* kWheelState = "WTIM_WHEEL_STATE";
inline constexpr const char* kSoilEstimate = "WTIM_SOIL_ESTIMATE";
inline constexpr const char* kTractionFf = "WTIM_TRACTION_FF";
inline constexpr const char* kHealth = "WTIM_HEALTH";
// inputs
inline constexpr const char* kGroundSpeed = "WTIM_GROUND_SPEED";
inline constexpr const char* kWheelLoad = "WTIM_WHEEL_LOAD";
inline constexpr const char* kAttitude = "WTIM_ATTITUDE";
inline constexpr const char* kBodyRate = "WTIM_BODY_RATE";
inline constexpr const char* kDrawbar = "WTIM_DRAWBAR";
inline constexpr const char* kSinkage = "WTIM_SINKAGE";
inline constexpr const char* kCommand = "WTIM_COMMAND";

}  // namespace wtim::channel
