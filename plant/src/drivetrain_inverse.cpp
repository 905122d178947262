#include "wtim/plant/drivetrain_inverse.h"

namespace wtim::plant {

MotorState motor_from_wheel(const drivers::DrivetrainConfig& d, double wheel_speed_rad_s, double wheel_torque_Nm) {
  MotorState m;
  m.speed_rad_s = wheel_speed_rad_s * d.gear_ratio;
  // The sign of the motor torque is the wheel torque's (N, eta > 0), so the
  // direction of power flow drivers decodes from (T_m, omega_m) is this one.
  const bool back_driven = wheel_torque_Nm * wheel_speed_rad_s < 0.0;
  m.torque_Nm =
      back_driven ? wheel_torque_Nm * d.efficiency / d.gear_ratio : wheel_torque_Nm / (d.gear_ratio * d.efficiency);
  m.current_A = m.torque_Nm / d.torque_constant_Nm_per_A;
  return m;
}

}  // namespace wtim::plant
