// Scenario 3's emulated sensors (issue 7): the frames of the rover's drives
// decode, through drivers' ODrive decoder and drivetrain conversion, to the
// simulated wheel speed and torque; the LCM inputs give the node the slip
// the simulation had; the [hil] table is checked strictly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/kinematics.h"
#include "wtim/vehicle/hil_drives.h"
#include "wtim/vehicle/hil_inputs.h"

namespace wtim::vehicle {
namespace {

namespace odrive = drivers::odrive;

/// float32 on the wire: relative rounding of about 6e-8, with room for the
/// product of a few of them.
constexpr double kFloatRel = 1e-6;

VehicleSpec noise_free_hil() {
  VehicleSpec s = load_vehicle_spec(WTIM_SOURCE_DIR "/data/vehicle/rover4-hil.toml");
  s.hil.velocity_noise_rev_s = s.hil.current_noise_A = s.hil.ground_speed_noise_m_s = 0.0;
  s.hil.load_noise_N = s.hil.sinkage_noise_m = s.hil.gyro_noise_rad_s = 0.0;
  return s;
}

struct Recorder : plant::FrameSink {
  void send(const drivers::CanFrame& frame) override { frames.push_back(frame); }
  std::vector<drivers::CanFrame> frames;
};

int wheel_of_node(const HilSpec& hil, std::uint8_t node) {
  for (std::size_t i = 0; i < hil.node_ids.size(); ++i) {
    if (hil.node_ids[i] == node) return static_cast<int>(i);
  }
  return -1;
}

TEST(HilDrives, FramesDecodeToTheSimulatedWheelSpeedAndTorque) {
  const VehicleSpec spec = noise_free_hil();
  Simulation sim(spec);
  DriveEmulator drives(spec.hil, spec.wheels.size());
  const drivers::DrivetrainConfig dt = drivetrain_of(spec.hil);
  odrive::Decoder decoder;
  Recorder rec;
  const double duration_s = 10.0;  // into the first split ramp: driving and braking axles
  int speed_checks = 0, torque_checks = 0, braking = 0;
  const long steps = std::lround(duration_s / spec.timestep_s);
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    rec.frames.clear();
    drives.step(sim, spec.hil.epoch_s + sim.time_s(), rec);
    for (const drivers::CanFrame& f : rec.frames) {
      EXPECT_EQ(f.timestamp_ns, std::llround((spec.hil.epoch_s + sim.time_s()) * 1e6) * 1000) << "whole microseconds";
      odrive::Message m;
      ASSERT_TRUE(decoder.decode(f, m).accepted);
      const int w = wheel_of_node(spec.hil, m.node_id);
      ASSERT_GE(w, 0);
      const double omega = sim.wheel_speed_rad_s(w);
      if (m.command == odrive::Command::kGetEncoderEstimates) {
        const double decoded = drivers::wheel_speed_from_motor_rad_s(dt, m.encoder.velocity_rev_s * drivers::kTwoPi);
        EXPECT_NEAR(decoded, omega, kFloatRel * std::abs(omega) + 1e-9);
        ++speed_checks;
      } else if (m.command == odrive::Command::kGetIq) {
        const double motor_Nm = drivers::motor_torque_from_current_Nm(dt, m.iq.measured_A);
        const double decoded = drivers::wheel_torque_from_motor_Nm(dt, motor_Nm, omega * dt.gear_ratio);
        const double truth = sim.applied_motor_torque_Nm(w);
        EXPECT_NEAR(decoded, truth, kFloatRel * std::abs(truth) + 1e-9);
        if (truth * omega < 0.0) ++braking;
        ++torque_checks;
      } else {
        EXPECT_EQ(m.command, odrive::Command::kHeartbeat);
        EXPECT_EQ(m.heartbeat.axis_state, 8) << "closed-loop control";
      }
    }
  }
  // 100 Hz encoder and Iq per wheel: one per 10 ms of each, from t = 1 ms on.
  const long expected = static_cast<long>(spec.wheels.size()) * std::lround(duration_s * spec.hil.encoder_hz);
  EXPECT_NEAR(speed_checks, expected, static_cast<long>(spec.wheels.size()));
  EXPECT_NEAR(torque_checks, expected, static_cast<long>(spec.wheels.size()));
  EXPECT_GT(braking, 0) << "the split makes the rear axle brake: back-driven drives are covered";
  EXPECT_EQ(drives.frames_sent(), decoder.accepted());
}

// The drives report the torque the servo applied.  Newton on the hinge:
// I dw/dt = applied + soil moment about the axle, with I the wheel's axial
// inertia plus the armature; MuJoCo's raw actuator force misses this by
// kv dt dw/dt (the implicit step's velocity derivative).
TEST(HilDrives, AppliedTorqueBalancesTheSoilMomentAndTheWheelInertia) {
  const VehicleSpec spec = noise_free_hil();
  Simulation sim(spec);
  const mjModel* m = sim.model();
  const int body = mj_name2id(m, mjOBJ_BODY, "wheel_l1");
  const int dof = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "spin_l1")];
  const double inertia = m->body_inertia[3 * body + 1] + m->dof_armature[dof];
  // What remains is the chassis' pitch acceleration, which reaches the hinge
  // through the wheel's inertia: a few mN m.  The raw actuator force is off
  // by kv dt dw/dt, 0.2 N m at the split's 1 rad/s^2.
  constexpr double kBalanceTolNm = 5e-3;
  double worst_applied = 0, worst_raw = 0;
  const long steps = std::lround(20.0 / spec.timestep_s);
  for (long k = 1; k <= steps; ++k) {
    const double before = sim.wheel_speed_rad_s(0);
    sim.step();
    if (sim.time_s() < 5.0) continue;  // after the start-up ramp
    const double accel = (sim.wheel_speed_rad_s(0) - before) / spec.timestep_s;
    const double soil_Nm = sim.wheel(0).moment_0_Nm.dot(sim.chassis().R_0c.col(1));
    worst_applied = std::max(worst_applied, std::abs(sim.applied_motor_torque_Nm(0) + soil_Nm - inertia * accel));
    worst_raw = std::max(worst_raw, std::abs(sim.motor_torque_Nm(0) + soil_Nm - inertia * accel));
  }
  std::printf("torque balance: applied %.2e N m, raw actuator force %.2e N m\n", worst_applied, worst_raw);
  EXPECT_LT(worst_applied, kBalanceTolNm);
  EXPECT_GT(worst_raw, kBalanceTolNm);
}

TEST(HilInputs, GroundSpeedGivesTheNodeTheSimulatedSlip) {
  const VehicleSpec spec = noise_free_hil();
  Simulation sim(spec);
  InputEmulator inputs(spec.hil, spec.wheels.size());
  const double r = sim.soils()[0].params.radius_m();
  const double weight_N = spec.total_mass_kg() * spec.gravity_m_s2;
  // The model evaluates at the start of a step, where the velocities the
  // messages read (cvel) are; the hinge speed is taken there too.
  constexpr double kSlipTol = 1e-9;
  constexpr double kLoadRel = 0.02;  // vertical accelerations of the chassis
  double min_slip = 1, max_slip = -1;
  const long steps = std::lround(20.0 / spec.timestep_s);
  std::vector<double> spin_at_start(spec.wheels.size());
  for (long k = 1; k <= steps; ++k) {
    for (int w = 0; w < sim.num_wheels(); ++w) spin_at_start[static_cast<std::size_t>(w)] = sim.wheel_speed_rad_s(w);
    sim.step();
    if (sim.time_s() < 3.0 || k % 100 != 0) continue;  // after the start-up ramp
    const ground_speed_t g = inputs.ground_speed(sim, 0);
    const wheel_load_t l = inputs.wheel_load(sim, 0);
    ASSERT_EQ(g.num_wheels, sim.num_wheels());
    double total_N = 0;
    for (int w = 0; w < sim.num_wheels(); ++w) {
      EXPECT_TRUE(g.wheel_valid[w]);
      EXPECT_LT(std::abs(g.wheel_v_y_m_s[w]), 1e-3 * std::abs(g.wheel_v_x_m_s[w])) << "a straight course";
      // The model's spin is the absolute one: hinge spin + chassis pitch
      // rate.  The encoder reads the hinge only (as on a real rover); the
      // node adds WTIM_BODY_RATE's pitch rate, and so does this comparison.
      const double pitch_rate = inputs.body_rate(sim, 0).pitch_rate_rad_s;
      const double slip =
          slip_from_speeds(spin_at_start[static_cast<std::size_t>(w)] + pitch_rate, g.wheel_v_x_m_s[w], r);
      EXPECT_NEAR(slip, sim.wheel(w).model.slip, kSlipTol) << "wheel " << w << " at " << sim.time_s() << " s";
      min_slip = std::min(min_slip, slip);
      max_slip = std::max(max_slip, slip);
      total_N += l.normal_load_N[w];
    }
    EXPECT_NEAR(total_N, weight_N, kLoadRel * weight_N);
    EXPECT_GT(l.normal_load_N[2], l.normal_load_N[0]) << "rear-heavy";
  }
  // The split excites the slip range: one axle drives, the other skids.
  EXPECT_GT(max_slip, 0.3);
  EXPECT_LT(min_slip, -0.05);
}

TEST(HilInputs, MessagesGoOutAtTheirRateOnTheLogsClock) {
  const VehicleSpec spec = noise_free_hil();
  Simulation sim(spec);
  InputEmulator inputs(spec.hil, spec.wheels.size());
  const std::string path = testing::TempDir() + "/hil_inputs.lcmlog";
  {
    lcm::LogFile log(path, "w");
    ASSERT_TRUE(log.good());
    const long steps = std::lround(1.0 / spec.timestep_s);  // 1 s
    for (long k = 0; k < steps; ++k) {
      sim.step();
      inputs.step(sim, spec.hil.epoch_s + sim.time_s(), &log);
    }
  }
  lcm::LogFile log(path, "r");
  int speeds = 0, loads = 0, rates = 0, other = 0;
  std::int64_t last = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    EXPECT_GE(e->timestamp, last);
    last = e->timestamp;
    const std::string ch = e->channel;
    if (ch == "WTIM_GROUND_SPEED") {
      ground_speed_t g;
      ASSERT_EQ(g.decode(e->data, 0, e->datalen), e->datalen);
      EXPECT_EQ(g.utime, e->timestamp);
      ++speeds;
    } else if (ch == "WTIM_WHEEL_LOAD") {
      ++loads;
    } else if (ch == "WTIM_BODY_RATE") {
      body_rate_t b;
      ASSERT_EQ(b.decode(e->data, 0, e->datalen), e->datalen);
      EXPECT_EQ(b.utime, e->timestamp);
      ++rates;
    } else {
      ++other;
    }
  }
  EXPECT_EQ(speeds, 100) << "100 Hz over 1 s";
  EXPECT_EQ(loads, spec.hil.load_sensor ? 100 : 0);
  EXPECT_EQ(rates, spec.hil.body_rate_sensor ? 100 : 0);
  EXPECT_EQ(other, 0) << "no drawbar pull, and no sinkage without hil.sinkage_sensor";
  EXPECT_NEAR(static_cast<double>(last) * 1e-6, spec.hil.epoch_s + 1.0, 0.011);
}

std::string hil_error(const std::string& hil_table) {
  const std::string src = WTIM_SOURCE_DIR "/data/vehicle/rover4-hil.toml";
  std::FILE* in = std::fopen(src.c_str(), "r");
  std::string text;
  for (int c; (c = std::fgetc(in)) != EOF;) text += static_cast<char>(c);
  std::fclose(in);
  text = text.substr(0, text.find("\n[hil]") + 1) + hil_table;
  const std::string path = testing::TempDir() + "/bad_hil.toml";
  std::FILE* out = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), out);
  std::fclose(out);
  try {
    load_vehicle_spec(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(HilSpecReader, BadKeysAreNamedWithTheirValue) {
  const std::string drives = "torque_constant_Nm_per_A = 0.03\ngear_ratio = 20.0\nefficiency = 0.9\n";
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3]\n" + drives).find("'hil.node_ids' has 3 entries for 4 wheels"),
            std::string::npos);
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3, 64]\n" + drives).find("hil.node_ids"), std::string::npos);
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3, 4]\ntorque_constant_Nm_per_A = 0.03\ngear_ratio = 20.0\n"
                      "efficiency = 1.5\n")
                .find("'hil.efficiency' = 1.5"),
            std::string::npos);
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3, 4]\ngear_ratio = 20.0\nefficiency = 0.9\n")
                .find("hil.torque_constant_Nm_per_A"),
            std::string::npos);
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3, 4]\n" + drives + "iq_hz = -1\n").find("'hil.iq_hz' = -1"),
            std::string::npos);
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3, 4]\n" + drives + "drawbar_sensor = true\n")
                .find("'hil.drawbar_sensor' is not a known setting"),
            std::string::npos);
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3, 4]\n" + drives + "seed = 1.5\n").find("'hil.seed' = 1.5"),
            std::string::npos);
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3, 4]\n" + drives + "interface = \"can 0\"\n")
                .find("'hil.interface' = 'can 0'"),
            std::string::npos);
  EXPECT_NE(hil_error("[hil]\nnode_ids = [1, 2, 3, 4]\n" + drives + "load_sensor = 1\n")
                .find("'hil.load_sensor' must be true or false"),
            std::string::npos);
  EXPECT_EQ(hil_error("[hil]\nnode_ids = [1, 2, 3, 4]\n" + drives), "");
}

}  // namespace
}  // namespace wtim::vehicle
