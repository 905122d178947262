#include "wtim/plant/drivetrain_inverse.h"

namespace wtim::plant {

MotorState motor_from_wheel(const drivers::DrivetrainConfig& d, int direction, double wheel_speed_rad_s,
                            double wheel_torque_Nm) {
  const double sign = static_cast<double>(direction);
  MotorState m;
  m.speed_rad_s = sign * wheel_speed_rad_s * d.gear_ratio;
  // The sign of the motor torque is the wheel torque's times the direction
  // (N, eta > 0), so the power flow drivers decodes from (T_m, omega_m) is
  // this one: a common sign does not change it.
  const bool back_driven = wheel_torque_Nm * wheel_speed_rad_s < 0.0;
  m.torque_Nm = sign * (back_driven ? wheel_torque_Nm * d.efficiency / d.gear_ratio
                                    : wheel_torque_Nm / (d.gear_ratio * d.efficiency));
  m.current_A = m.torque_Nm / d.torque_constant_Nm_per_A;
  return m;
}

}  // namespace wtim::plant
