// What happens along a run: the truth schedule, lifted mode, a controller
// reboot, and the robot's other inputs.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_fixture.h"
#include "wtim/kinematics.h"

namespace wtim::plant {
namespace {

namespace odrive = drivers::odrive;
using test::kStartTime_s;

constexpr double kExactTol = 1e-12;

/// The contact of `model` at the truth's motion, solved afresh (cold start).
SoilContact direct_contact(const ModelConfig& model, const WheelTruth& t, double load_N) {
  WheelMotion motion;
  motion.slip = t.slip;
  motion.wheel_speed_rad_s = t.wheel_speed_rad_s;
  SoilContact contact;
  EXPECT_TRUE(soil_contact(model, load_N, motion, 0.0, &contact).ok());
  return contact;
}

WheelPlant make_plant(const PlantConfig& c) {
  WheelPlant plant;
  std::string error;
  EXPECT_TRUE(plant.init(c, &error)) << error;
  return plant;
}

TEST(TruthSchedule, SoilSwitchesAtItsStartTime) {
  const PlantConfig c = test::noiseless("transition.toml");
  WheelPlant plant = make_plant(c);
  test::RecordingSink sink;
  const double dt_s = 0.01;
  double largest_step_Nm = 0.0, previous_Nm = 0.0;
  for (int i = 0; i * dt_s < 39.995; ++i) {
    plant.step(kStartTime_s + i * dt_s, sink);
    ASSERT_EQ(plant.truth(0).phase, 0);
    if (i > 0) largest_step_Nm = std::max(largest_step_Nm, std::abs(plant.truth(0).soil_torque_Nm - previous_Nm));
    previous_Nm = plant.truth(0).soil_torque_Nm;
  }
  plant.step(kStartTime_s + 40.0, sink);
  const WheelTruth& t = plant.truth(0);
  EXPECT_EQ(t.phase, 1);
  EXPECT_EQ(plant.phase(t.phase).name, "b_clay");
  // The change of soil is a jump, far beyond what the sweep moves in a step.
  EXPECT_GT(std::abs(t.soil_torque_Nm - previous_Nm), 10.0 * largest_step_Nm);
  // And it is the clay's torque at this motion.
  const SoilContact clay = direct_contact(c.schedule[1].model, t, c.wheels[0].load_N);
  EXPECT_NEAR(t.soil_torque_Nm, clay.soil_torque_Nm, 1e-9 * std::abs(clay.soil_torque_Nm));
  plant.step(kStartTime_s + 80.0, sink);
  EXPECT_EQ(plant.truth(0).phase, 2);
}

TEST(TruthSchedule, TruthIsTheEquilibriumOfTheProfile) {
  const PlantConfig c = test::noiseless("sim_fjs1.toml");
  WheelPlant plant = make_plant(c);
  test::RecordingSink sink;
  test::run(plant, sink, 0.0, 7.3, 0.1);
  const WheelTruth& t = plant.truth(0);
  EXPECT_NEAR(t.slip, sweep_slip(c.drive, 0.0, t.time_s - plant.start_time_s()), kExactTol);
  EXPECT_NEAR(slip_from_speeds(t.wheel_speed_rad_s, t.v_x_m_s, c.truth.params.radius_m()), t.slip, kExactTol);
  const SoilContact direct = direct_contact(c.truth, t, t.load_N);
  // Warm and cold starts converge to one equilibrium, within the solver's tolerance.
  EXPECT_NEAR(t.sinkage_m, direct.sinkage_m, 1e-9);
  EXPECT_NEAR(t.wheel_torque_Nm, direct.wheel_torque_Nm, 1e-6 * std::abs(direct.wheel_torque_Nm));
}

/// Sends Set_Input_Vel to every wheel.
void command_velocity(WheelPlant& plant, float motor_rev_s, double time_s) {
  test::RecordingSink none;
  for (const PlantWheel& w : plant.config().wheels) {
    drivers::CanFrame f;
    ASSERT_TRUE(odrive::encode_set_input_vel(w.node_id, motor_rev_s, 0.0F, f));
    plant.on_frame(f, time_s, none);
  }
  EXPECT_TRUE(none.frames.empty());
}

TEST(LiftedMode, FollowsSetInputVelWithAFirstOrderLagAndOnlyFriction) {
  const PlantConfig c = test::noiseless("sim_fjs1.toml");
  WheelPlant plant = make_plant(c);
  test::RecordingSink sink;
  plant.set_lifted(true);
  plant.step(kStartTime_s, sink);
  EXPECT_EQ(plant.truth(0).motor_speed_rad_s, 0.0);
  const float command_rev_s = 5.0F;
  command_velocity(plant, command_rev_s, kStartTime_s);
  const double tau_s = c.lifted_time_constant_s;
  plant.step(kStartTime_s + tau_s, sink);
  const double lag_s = plant.truth(0).time_s - plant.start_time_s();  // tau, to the clock's resolution
  EXPECT_NEAR(rev_per_s(plant.truth(0).motor_speed_rad_s), command_rev_s * (1.0 - std::exp(-lag_s / tau_s)), kExactTol);
  test::run(plant, sink, tau_s, 20.0 * tau_s, 0.001);
  const WheelTruth& t = plant.truth(0);
  EXPECT_NEAR(rev_per_s(t.motor_speed_rad_s), command_rev_s, 1e-6);
  EXPECT_TRUE(t.lifted);
  EXPECT_EQ(t.soil_torque_Nm, 0.0);
  EXPECT_EQ(t.load_N, 0.0);
  // Only the truth's drivetrain friction: T_c sgn(w) + b_v w.
  const double omega = t.wheel_speed_rad_s;
  const double coulomb = c.truth.params.values[kNumCoreParams + 1];
  const double viscous = c.truth.params.values[kNumCoreParams + 2];
  EXPECT_NEAR(t.wheel_torque_Nm, coulomb + viscous * omega, kExactTol);
  EXPECT_EQ(plant.counters().velocity_commands, 1u);
  EXPECT_EQ(plant.inputs().ground_speed_m_s, 0.0);
}

TEST(LiftedMode, BadCommandsAreCountedNotObeyed) {
  const PlantConfig c = test::noiseless("sim_fjs1.toml");
  WheelPlant plant = make_plant(c);
  test::RecordingSink sink;
  plant.set_lifted(true);
  plant.step(kStartTime_s, sink);
  drivers::CanFrame f;
  ASSERT_TRUE(odrive::encode_set_input_vel(1, 3.0F, 0.0F, f));
  f.len = 4;
  plant.on_frame(f, kStartTime_s, sink);
  ASSERT_TRUE(odrive::encode_set_input_vel(1, 3.0F, 0.0F, f));
  f.data[3] = 0x7F, f.data[2] = 0xC0;  // a NaN
  plant.on_frame(f, kStartTime_s, sink);
  test::run(plant, sink, 0.0, 0.5, 0.01);
  EXPECT_EQ(plant.counters().rejected_commands, 2u);
  EXPECT_EQ(plant.truth(0).motor_speed_rad_s, 0.0);
}

TEST(Reboot, HeartbeatGapThenIdleThenClosedLoop) {
  const PlantConfig c = test::noiseless("sim_fjs1.toml");
  WheelPlant plant = make_plant(c);
  test::RecordingSink sink;
  test::run(plant, sink, 0.0, 2.0, 0.01);
  const double position_before = plant.truth(0).position_rev;
  ASSERT_GT(position_before, 1.0);
  const double reboot_s = kStartTime_s + 2.005, down_s = 0.5;
  plant.reboot(0, reboot_s, down_s);
  const std::size_t before = sink.frames.size();
  test::RecordingSink none;
  plant.on_frame(odrive::encode_request(1, odrive::Command::kGetIq), reboot_s + 0.1, none);
  EXPECT_TRUE(none.frames.empty());
  EXPECT_EQ(plant.counters().frames_while_down, 1u);
  test::run(plant, sink, 2.01, 4.0, 0.01);
  odrive::Decoder decoder;
  double first_after_s = 0.0, closed_loop_again_s = 0.0;
  for (std::size_t i = before; i < sink.frames.size(); ++i) {
    const drivers::CanFrame& f = sink.frames[i];
    EXPECT_FALSE(f.time_s() >= reboot_s && f.time_s() < reboot_s + down_s) << "a frame during the reboot";
    odrive::Message m;
    ASSERT_TRUE(decoder.decode(f, m).ok());
    if (first_after_s == 0.0) first_after_s = f.time_s();
    if (m.command == odrive::Command::kHeartbeat && m.heartbeat.axis_state == kAxisStateClosedLoop &&
        closed_loop_again_s == 0.0) {
      closed_loop_again_s = f.time_s();
    }
    if (m.command == odrive::Command::kHeartbeat && closed_loop_again_s == 0.0) {
      EXPECT_EQ(m.heartbeat.axis_state, kAxisStateIdle);
    }
    if (m.command == odrive::Command::kGetIq && f.time_s() < reboot_s + down_s + c.reboot_idle_s) {
      EXPECT_EQ(m.iq.measured_A, 0.0F);  // an idle axis drives no current
    }
    if (m.command == odrive::Command::kGetEncoderEstimates && f.time_s() < reboot_s + down_s + 0.05) {
      EXPECT_LT(m.encoder.position_rev, 0.1 * position_before);  // position restarts at 0
    }
  }
  EXPECT_NEAR(first_after_s, reboot_s + down_s, 0.01);
  EXPECT_GE(closed_loop_again_s, reboot_s + down_s + c.reboot_idle_s);
  EXPECT_LT(closed_loop_again_s, reboot_s + down_s + c.reboot_idle_s + 1.0 / c.rates.heartbeat_hz + 1e-6);
  // Every frame due in the gap is counted as suppressed.
  const double due_per_s = c.rates.encoder_hz + c.rates.iq_hz + c.rates.heartbeat_hz;
  EXPECT_NEAR(static_cast<double>(plant.counters().suppressed_while_down), due_per_s * down_s, 3.0);
  EXPECT_EQ(plant.counters().reboots, 1u);
  plant.reboot(7, reboot_s, 1.0);
  EXPECT_EQ(plant.counters().rejected_calls, 1u);
}

TEST(RobotInputs, AreTheTruthWithoutNoise) {
  PlantConfig c = test::noiseless("sim_fjs1_4wd.toml");
  c.sensors.drawbar = true;
  c.drive.slip_angle_rad = 8.0 * kDegToRad;
  WheelPlant plant = make_plant(c);
  test::RecordingSink sink;
  test::run(plant, sink, 0.0, 1.23, 0.01);
  const RobotInputs& in = plant.inputs();
  EXPECT_NEAR(in.time_s, kStartTime_s + 1.23, 1e-6);
  EXPECT_NEAR(in.ground_speed_m_s, c.drive.ground_speed_m_s, kExactTol);
  ASSERT_EQ(in.num_wheels, 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const WheelTruth& t = plant.truth(i);
    const WheelInputs& w = in.wheels[i];
    EXPECT_DOUBLE_EQ(t.time_s, in.time_s);
    EXPECT_TRUE(w.speed_valid);
    EXPECT_TRUE(w.drawbar_valid);
    EXPECT_FALSE(w.sinkage_valid);
    EXPECT_EQ(w.drawbar_N, t.drawbar_N);
    EXPECT_EQ(w.lateral_N, t.lateral_N);
    EXPECT_GT(w.lateral_N, 0.0);  // beta > 0 gives F_y > 0
    EXPECT_NEAR(slip_from_speeds(t.wheel_speed_rad_s, w.v_x_m_s, c.truth.params.radius_m()), t.slip, kExactTol);
    EXPECT_NEAR(slip_angle_from_velocity(w.v_x_m_s, w.v_y_m_s), c.drive.slip_angle_rad, kExactTol);
  }
  // Each wheel sweeps at its own phase.
  EXPECT_NE(plant.truth(0).slip, plant.truth(1).slip);
}

}  // namespace
}  // namespace wtim::plant
