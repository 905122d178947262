// From wheel quantities back to what the motor controller reports: the exact
// inverse of drivers' wheel_speed_from_motor_rad_s, wheel_torque_from_motor_Nm
// and motor_torque_from_current_Nm, so that the node's decode of the plant's
// frames recovers the wheel's speed and torque (to float32 rounding).
#pragma once

#include "wtim/drivers/wheel_measurement.hpp"

namespace wtim::plant {

struct MotorState {
  double speed_rad_s = 0.0;  ///< [rad/s] motor shaft
  double torque_Nm = 0.0;    ///< [N.m] motor shaft
  double current_A = 0.0;    ///< [A] q-axis
};

/// Motor speed = direction * wheel speed * N.  Motor torque: when the motor
/// drives the wheel (wheel torque and speed of one sign, or standstill)
/// T_m = direction * T_w / (N eta), when the wheel back-drives the motor
/// T_m = direction * T_w eta / N.  Current = T_m / K_t.  `direction` is -1
/// for a mirrored motor (drivers::WheelChannel::direction).
MotorState motor_from_wheel(const drivers::DrivetrainConfig& drivetrain, int direction, double wheel_speed_rad_s,
                            double wheel_torque_Nm);

/// [rad/s] -> [rev/s], the unit of ODrive's encoder estimates.
constexpr double rev_per_s(double rad_s) { return rad_s / drivers::kTwoPi; }

}  // namespace wtim::plant
