// The drive profile and the drivetrain inverse: slip -> wheel speed undoes
// firmware_lib's slip_from_speeds, and wheel -> motor undoes drivers'.
#include <gtest/gtest.h>

#include <cmath>

#include "wtim/kinematics.h"
#include "wtim/plant/drive_profile.h"
#include "wtim/plant/drivetrain_inverse.h"

namespace wtim::plant {
namespace {

constexpr double kRoundTripRelTol = 1e-12;

TEST(DriveProfile, TriangleSweepBetweenItsBounds) {
  DriveProfile d;
  d.slip_min = 0.1;
  d.slip_max = 0.7;
  d.sweep_period_s = 10.0;
  EXPECT_DOUBLE_EQ(sweep_slip(d, 0.0, 0.0), d.slip_min);
  EXPECT_DOUBLE_EQ(sweep_slip(d, 0.0, 5.0), d.slip_max);
  EXPECT_DOUBLE_EQ(sweep_slip(d, 0.0, 10.0), d.slip_min);
  for (double t = 0.0; t < 30.0; t += 0.37) {
    const double s = sweep_slip(d, 0.0, t);
    EXPECT_GE(s, d.slip_min);
    EXPECT_LE(s, d.slip_max);
    EXPECT_NEAR(s, sweep_slip(d, 0.0, t + d.sweep_period_s), 1e-12);                              // periodic
    EXPECT_NEAR(s, sweep_slip(d, 0.0, 2 * d.sweep_period_s - t), 1e-12);                          // symmetric
    EXPECT_NEAR(sweep_slip(d, 0.25, t), sweep_slip(d, 0.0, t + 0.25 * d.sweep_period_s), 1e-12);  // phase offset
  }
}

TEST(DriveProfile, WheelSpeedGivesBackTheSlip) {
  const double r = 0.092;
  for (const SlipDefinition def : {SlipDefinition::kLongitudinal, SlipDefinition::kTotalSpeed}) {
    for (double beta_deg : {0.0, 8.0, -20.0}) {
      for (double s = -0.9; s <= 0.91; s += 0.1) {
        DriveProfile d;
        d.slip_min = d.slip_max = s;
        d.slip_angle_rad = beta_deg * kDegToRad;
        const WheelMotion m = wheel_motion(d, 0.0, r, def, 1.0);
        const double speed = def == SlipDefinition::kTotalSpeed ? std::hypot(m.v_x_m_s, m.v_y_m_s) : m.v_x_m_s;
        EXPECT_NEAR(slip_from_speeds(m.wheel_speed_rad_s, speed, r), s, kRoundTripRelTol) << s << " " << beta_deg;
        EXPECT_NEAR(slip_angle_from_velocity(m.v_x_m_s, m.v_y_m_s), d.slip_angle_rad, kRoundTripRelTol);
        EXPECT_NEAR(std::hypot(m.v_x_m_s, m.v_y_m_s), d.ground_speed_m_s, kRoundTripRelTol);
      }
    }
  }
}

TEST(DrivetrainInverse, DriversDecodeGivesBackTheWheel) {
  drivers::DrivetrainConfig d;
  d.torque_constant_Nm_per_A = 0.0306;
  d.gear_ratio = 20.0;
  d.efficiency = 0.85;
  // A mirrored motor (direction -1) reports the opposite signs; drivers'
  // WheelAssembler multiplies its decode by the direction again.
  for (int direction : {1, -1}) {
    const double sign = direction;
    for (double omega : {2.0, -2.0, 0.0}) {
      for (double torque : {3.0, -3.0, 0.0}) {
        const MotorState m = motor_from_wheel(d, direction, omega, torque);
        const double motor_torque = drivers::motor_torque_from_current_Nm(d, m.current_A);
        EXPECT_NEAR(sign * drivers::wheel_speed_from_motor_rad_s(d, m.speed_rad_s), omega, kRoundTripRelTol);
        EXPECT_NEAR(sign * drivers::wheel_torque_from_motor_Nm(d, motor_torque, m.speed_rad_s), torque,
                    kRoundTripRelTol * 3.0)
            << direction << " " << omega << " " << torque;
      }
    }
  }
  EXPECT_DOUBLE_EQ(motor_from_wheel(d, -1, 2.0, 3.0).speed_rad_s, -motor_from_wheel(d, 1, 2.0, 3.0).speed_rad_s);
  // Driving costs the motor more torque than the wheel gets (per N); braking less.
  EXPECT_GT(motor_from_wheel(d, 1, 2.0, 3.0).torque_Nm * d.gear_ratio, 3.0);
  EXPECT_LT(motor_from_wheel(d, 1, -2.0, 3.0).torque_Nm * d.gear_ratio, 3.0);
}

}  // namespace
}  // namespace wtim::plant
