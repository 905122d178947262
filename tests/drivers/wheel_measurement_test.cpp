#include "wtim/drivers/wheel_measurement.hpp"

#include <gtest/gtest.h>

#include <utility>

namespace wtim::drivers {
namespace {

constexpr double kTol = 1e-9;
constexpr std::int64_t kMs = 1000000;  // [ns]

WheelConfig two_wheels() {
  WheelConfig c;
  c.num_wheels = 2;
  c.wheels[0] = {1, 0, {0.05, 50.0, 0.8}};
  c.wheels[1] = {2, 3, {0.05, 25.0, 0.9}};
  c.max_pair_skew_s = 0.002;
  return c;
}

odrive::Message encoder_msg(std::uint8_t node, float vel_rev_s, std::int64_t t_ns) {
  odrive::Message m;
  m.command = odrive::Command::kGetEncoderEstimates;
  m.node_id = node;
  m.timestamp_ns = t_ns;
  m.encoder.velocity_rev_s = vel_rev_s;
  return m;
}

odrive::Message iq_msg(std::uint8_t node, float iq_A, std::int64_t t_ns) {
  odrive::Message m;
  m.command = odrive::Command::kGetIq;
  m.node_id = node;
  m.timestamp_ns = t_ns;
  m.iq.measured_A = iq_A;
  return m;
}

TEST(WheelConversion, GearboxAndEfficiency) {
  const DrivetrainConfig d{0.05, 50.0, 0.8};
  EXPECT_NEAR(motor_torque_from_current_Nm(d, 10.0), 0.5, kTol);
  EXPECT_NEAR(wheel_speed_from_motor_rad_s(d, 100.0), 2.0, kTol);
  // Driving: losses reduce wheel torque.  Back-driven: the wheel must supply more.
  EXPECT_NEAR(wheel_torque_from_motor_Nm(d, 0.5, 100.0), 0.5 * 50.0 * 0.8, kTol);
  EXPECT_NEAR(wheel_torque_from_motor_Nm(d, -0.5, -100.0), -0.5 * 50.0 * 0.8, kTol);
  EXPECT_NEAR(wheel_torque_from_motor_Nm(d, -0.5, 100.0), -0.5 * 50.0 / 0.8, kTol);
  EXPECT_NEAR(wheel_torque_from_motor_Nm(d, 0.5, 0.0), 0.5 * 50.0 * 0.8, kTol);
}

TEST(WheelConversion, ValidateCatchesBadConfigs) {
  WheelConfigError e;
  EXPECT_TRUE(validate(two_wheels(), e)) << e.field;
  WheelConfig c = two_wheels();
  c.wheels[1].node_id = 1;
  EXPECT_FALSE(validate(c, e));
  EXPECT_STREQ(e.field, "wheels.node_id");
  c = two_wheels();
  c.wheels[1].wheel_index = 0;
  EXPECT_FALSE(validate(c, e));
  c = two_wheels();
  c.wheels[0].drivetrain.efficiency = 1.2;
  EXPECT_FALSE(validate(c, e));
  EXPECT_STREQ(e.field, "wheels.efficiency");
  c = two_wheels();
  c.wheels[0].drivetrain.gear_ratio = 0.0;
  EXPECT_FALSE(validate(c, e));
  c = two_wheels();
  c.num_wheels = 0;
  EXPECT_FALSE(validate(c, e));
}

TEST(WheelAssembler, PairsOdriveSpeedAndCurrentPerWheel) {
  WheelAssembler a(two_wheels());
  WheelMeasurement m;
  EXPECT_FALSE(a.update(encoder_msg(2, 5.0F, 1000 * kMs), m));
  EXPECT_FALSE(a.update(encoder_msg(1, 10.0F, 1000 * kMs), m));
  ASSERT_TRUE(a.update(iq_msg(2, 4.0F, 1001 * kMs), m));
  EXPECT_EQ(m.wheel_index, 3);
  EXPECT_EQ(m.node_id, 2);
  EXPECT_NEAR(m.time_s, 1.001, kTol);
  EXPECT_NEAR(m.motor_speed_rad_s, 5.0 * kTwoPi, 1e-6);
  EXPECT_NEAR(m.wheel_speed_rad_s, 5.0 * kTwoPi / 25.0, 1e-6);
  EXPECT_NEAR(m.motor_current_A, 4.0, kTol);
  EXPECT_NEAR(m.motor_torque_Nm, 0.2, 1e-7);
  EXPECT_NEAR(m.wheel_torque_Nm, 0.2 * 25.0 * 0.9, 1e-6);
  ASSERT_TRUE(a.update(iq_msg(1, -2.0F, 1000 * kMs), m));
  EXPECT_EQ(m.wheel_index, 0);
  EXPECT_LT(m.wheel_torque_Nm, 0.0);
}

TEST(WheelAssembler, AMirroredMotorDrivesItsWheelForward) {
  // The left side of a rover: the same drive and frames, the motor mounted
  // the other way round.  Its wheel's speed and torque are the right side's
  // with the sign changed, gearbox losses included (driving stays driving).
  WheelConfig mirrored = two_wheels();
  mirrored.wheels[1].direction = -1;
  WheelAssembler right(two_wheels()), left(mirrored);
  WheelMeasurement r, l;
  for (const auto& [speed_rev_s, iq_A] : {std::pair{5.0F, 4.0F}, std::pair{5.0F, -4.0F}, std::pair{-5.0F, 4.0F}}) {
    right.update(encoder_msg(2, speed_rev_s, 1000 * kMs), r);
    left.update(encoder_msg(2, speed_rev_s, 1000 * kMs), l);
    ASSERT_TRUE(right.update(iq_msg(2, iq_A, 1001 * kMs), r));
    ASSERT_TRUE(left.update(iq_msg(2, iq_A, 1001 * kMs), l));
    EXPECT_DOUBLE_EQ(l.wheel_speed_rad_s, -r.wheel_speed_rad_s);
    EXPECT_DOUBLE_EQ(l.wheel_torque_Nm, -r.wheel_torque_Nm);
    EXPECT_DOUBLE_EQ(l.motor_speed_rad_s, r.motor_speed_rad_s) << "the motor's own values stay as reported";
    EXPECT_DOUBLE_EQ(l.motor_torque_Nm, r.motor_torque_Nm);
  }
}

TEST(WheelConversion, ADirectionOtherThanPlusOrMinusOneIsRefused) {
  WheelConfig c = two_wheels();
  c.wheels[1].direction = 0;
  WheelConfigError e;
  EXPECT_FALSE(validate(c, e));
  EXPECT_STREQ(e.field, "wheels.direction");
  c.wheels[1].direction = -1;
  EXPECT_TRUE(validate(c, e));
}

TEST(WheelAssembler, RefusesSkewedPairsAndCountsUnmappedNodes) {
  WheelAssembler a(two_wheels());
  WheelMeasurement m;
  EXPECT_FALSE(a.update(encoder_msg(1, 1.0F, 1000 * kMs), m));
  EXPECT_FALSE(a.update(iq_msg(1, 1.0F, 1010 * kMs), m)) << "10 ms apart, limit 2 ms";
  EXPECT_EQ(a.skewed_pairs(), 1U);
  // The newer current sample is kept and pairs with the next speed sample.
  EXPECT_TRUE(a.update(encoder_msg(1, 1.0F, 1011 * kMs), m));
  EXPECT_FALSE(a.update(encoder_msg(9, 1.0F, 0), m));
  EXPECT_EQ(a.unmapped_nodes(), 1U);
}

TEST(WheelAssembler, UsesDriveTorqueWhenConfigured) {
  WheelConfig c = two_wheels();
  c.torque_source = TorqueSource::kFromDriveEstimate;
  WheelAssembler a(c);
  WheelMeasurement m;
  EXPECT_FALSE(a.update(iq_msg(1, 3.0F, 0), m)) << "current ignored when torque comes from the drive";
  odrive::Message t;
  t.command = odrive::Command::kGetTorques;
  t.node_id = 1;
  t.torques.estimate_Nm = 0.3F;
  EXPECT_FALSE(a.update(t, m));
  ASSERT_TRUE(a.update(encoder_msg(1, 2.0F, 0), m));
  EXPECT_NEAR(m.motor_torque_Nm, 0.3, 1e-7);
  EXPECT_EQ(m.torque_source, TorqueSource::kFromDriveEstimate);
}

TEST(WheelAssembler, Cia402SampleWithSpeedAndCurrentCompletesAtOnce) {
  WheelAssembler a(two_wheels());
  cia402::Sample s;
  s.node_id = 1;
  s.fields = cia402::kHasVelocity | cia402::kHasCurrent | cia402::kHasStatusword;
  s.motor_velocity_rad_s = 100.0;
  s.motor_current_A = 2.0;
  s.timestamp_ns = 5 * kMs;
  WheelMeasurement m;
  ASSERT_TRUE(a.update(s, m));
  EXPECT_NEAR(m.wheel_speed_rad_s, 2.0, kTol);
  EXPECT_NEAR(m.wheel_torque_Nm, 0.1 * 50.0 * 0.8, kTol);
}

}  // namespace
}  // namespace wtim::drivers
