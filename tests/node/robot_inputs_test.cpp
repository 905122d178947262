// Time alignment of the non-CAN inputs, and the samples built from them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "node_test_support.h"
#include "wtim/estimator/input_noise.h"
#include "wtim/node/robot_inputs.h"
#include "wtim/node/sample_aligner.h"
#include "wtim/node/sample_averager.h"
#include "wtim/node/sample_builder.h"

namespace wtim::node {
namespace {

constexpr double kTol = 1e-12;

ground_speed_t vehicle_speed(double t_s, double v_x, double yaw_rate = 0.0) {
  ground_speed_t m{};
  m.utime = s_to_utime(t_s);
  m.source = ground_speed_t::SOURCE_VEHICLE;
  m.v_x_m_s = v_x;
  m.yaw_rate_rad_s = yaw_rate;
  return m;
}

class RobotInputsTest : public ::testing::Test {
 protected:
  NodeConfig config = test::sim_config();
  RobotInputs inputs{&config};
};

TEST_F(RobotInputsTest, InterpolatesBetweenMessagesAndHoldsOnlyWithinTheTolerance) {
  ASSERT_EQ(inputs.on_ground_speed(vehicle_speed(100.00, 0.10)), InputReject::kNone);
  ASSERT_EQ(inputs.on_ground_speed(vehicle_speed(100.02, 0.12)), InputReject::kNone);
  WheelVelocity v;
  ASSERT_TRUE(inputs.wheel_velocity(0, 100.01, &v));
  EXPECT_NEAR(v.v_x_m_s, 0.11, kTol);
  const double tol = config.timeouts.align_tolerance_s;
  ASSERT_TRUE(inputs.wheel_velocity(0, 100.02 + 0.9 * tol, &v));
  EXPECT_NEAR(v.v_x_m_s, 0.12, kTol);
  EXPECT_FALSE(inputs.wheel_velocity(0, 100.02 + 1.1 * tol, &v));
  EXPECT_FALSE(inputs.wheel_velocity(0, 100.0 - 1.1 * tol, &v));
}

TEST_F(RobotInputsTest, YawRateMovesEachWheelByItsPlacement) {
  const double yaw = 0.5;
  inputs.on_ground_speed(vehicle_speed(1.0, 0.2, yaw));
  for (std::size_t w = 0; w < config.wheels.num_wheels; ++w) {
    WheelVelocity v;
    ASSERT_TRUE(inputs.wheel_velocity(w, 1.0, &v));
    EXPECT_NEAR(v.v_x_m_s, 0.2 - yaw * config.placement[w].y_m, kTol) << w;
    EXPECT_NEAR(v.v_y_m_s, yaw * config.placement[w].x_m, kTol) << w;
  }
}

TEST_F(RobotInputsTest, BadMessagesAreCountedNotUsed) {
  ground_speed_t nan = vehicle_speed(1.0, std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(inputs.on_ground_speed(nan), InputReject::kNotFinite);
  inputs.on_ground_speed(vehicle_speed(2.0, 0.1));
  EXPECT_EQ(inputs.on_ground_speed(vehicle_speed(1.5, 0.1)), InputReject::kOutOfOrder);
  drawbar_t d{};
  d.wheel_index = 7;  // the config has four wheels
  EXPECT_EQ(inputs.on_drawbar(d), InputReject::kBadWheel);
  EXPECT_EQ(inputs.rejected(), 3u);
  WheelVelocity v;
  ASSERT_TRUE(inputs.wheel_velocity(0, 2.0, &v));
  EXPECT_EQ(v.v_x_m_s, 0.1);
}

TEST_F(RobotInputsTest, StaticLoadsFollowTheAttitudeAndMeasuredLoadsWin) {
  bool from_config = false;
  EXPECT_DOUBLE_EQ(inputs.wheel_load_N(0, 5.0, &from_config), config.static_load_N[0]);
  EXPECT_TRUE(from_config);
  attitude_t a{};
  a.utime = s_to_utime(5.0);
  a.pitch_rad = 0.3;
  inputs.on_attitude(a);
  EXPECT_NEAR(inputs.wheel_load_N(0, 5.0, &from_config), config.static_load_N[0] * std::cos(0.3), kTol);
  wheel_load_t l{};
  l.utime = s_to_utime(5.0);
  l.num_wheels = 4;
  l.valid[2] = true;
  l.normal_load_N[2] = 80.0;
  inputs.on_wheel_load(l);
  EXPECT_DOUBLE_EQ(inputs.wheel_load_N(2, 5.1, &from_config), 80.0);
  EXPECT_FALSE(from_config);
  EXPECT_TRUE(inputs.wheel_load_N(1, 5.1, &from_config) > 0.0 && from_config);  // not valid for wheel 1
}

TEST_F(RobotInputsTest, StaleBitsAppearOnlyForChannelsThatWentQuiet) {
  EXPECT_EQ(inputs.stale_inputs(10.0), kInputGroundSpeed);  // never heard: the one required input
  inputs.on_ground_speed(vehicle_speed(10.0, 0.1));
  EXPECT_EQ(inputs.stale_inputs(10.1), 0);
  EXPECT_EQ(inputs.stale_inputs(10.0 + 2 * config.timeouts.input_stale_s), kInputGroundSpeed);
}

TEST_F(RobotInputsTest, TheSampleCarriesSlipFromTheSpeedsAndTheMeasuredTorque) {
  inputs.on_ground_speed(vehicle_speed(3.0, 0.1));
  drivers::WheelMeasurement m;
  m.wheel_index = 1;
  m.time_s = 3.0;
  const double r = config.model.params.radius_m();
  m.wheel_speed_rad_s = 0.1 / (r * (1.0 - 0.3));  // slip 0.3 by eq 20
  m.wheel_torque_Nm = 1.5;
  const WheelSample s = build_sample(m, inputs, config, false);
  EXPECT_TRUE(s.usable());
  EXPECT_EQ(s.fit.wheel, 1);  // a slip error is shared within one wheel only (slip_correlation.h)
  EXPECT_NEAR(s.fit.slip, 0.3, kTol);
  EXPECT_NEAR(s.fit.slip_angle_rad, -config.placement[1].x_m * 0.0, kTol);
  EXPECT_EQ(s.fit.value[static_cast<std::size_t>(Channel::kTorque)], 1.5);
  EXPECT_TRUE(s.fit.has(Channel::kTorque));
  EXPECT_FALSE(s.fit.has(Channel::kDrawbar));
  EXPECT_TRUE(s.flags & kFlagLoadFromConfig);
  m.time_s = 3.0 + 2 * config.timeouts.align_tolerance_s;
  EXPECT_FALSE(build_sample(m, inputs, config, false).usable());
  m.time_s = 3.0;
  EXPECT_FALSE(build_sample(m, inputs, config, true).usable());
}

body_rate_t pitching(double t_s, double pitch_rate_rad_s, double sigma_rad_s = -1.0) {
  body_rate_t m{};
  m.utime = s_to_utime(t_s);
  m.pitch_rate_rad_s = pitch_rate_rad_s;
  m.sigma_rad_s = sigma_rad_s;
  return m;
}

TEST_F(RobotInputsTest, SlipIsTakenFromTheSpinOverGroundWhenThePitchRateIsPublished) {
  // The encoder turns with the chassis: pitching nose down at q, a wheel
  // whose hinge turns at omega spins at omega + q over the ground.
  inputs.on_ground_speed(vehicle_speed(3.0, 0.1));
  const double r = config.model.params.radius_m(), q = 0.01;
  drivers::WheelMeasurement m;
  m.wheel_index = 0;
  m.time_s = 3.0;
  m.wheel_speed_rad_s = 0.1 / (r * (1.0 - 0.3)) - q;  // slip 0.3 over ground
  const double hinge_slip = build_sample(m, inputs, config, false).fit.slip;
  EXPECT_NEAR(hinge_slip, 1.0 - 0.1 / (r * m.wheel_speed_rad_s), kTol) << "without a gyro the slip is the hinge's";
  EXPECT_LT(hinge_slip, 0.3 - 0.004);
  ASSERT_EQ(inputs.on_body_rate(pitching(3.0, q, 0.002)), InputReject::kNone);
  const WheelSample s = build_sample(m, inputs, config, false);
  EXPECT_NEAR(s.fit.slip, 0.3, kTol);
  EXPECT_EQ(s.fit.omega_rad_s, m.wheel_speed_rad_s) << "the drivetrain's losses follow the hinge";
  EXPECT_EQ(s.pitch_rate_sigma_rad_s, 0.002);
  m.time_s = 3.0 + 2 * config.timeouts.align_tolerance_s;  // the rate is too old for this one
  inputs.on_ground_speed(vehicle_speed(m.time_s, 0.1));
  const WheelSample late = build_sample(m, inputs, config, false);
  EXPECT_NEAR(late.fit.slip, hinge_slip, kTol);
  EXPECT_EQ(late.pitch_rate_sigma_rad_s, 0.0);
}

TEST_F(RobotInputsTest, BodyRatesAreCheckedAndTheNearerOfTheNewestTwoIsUsed) {
  EXPECT_EQ(inputs.on_body_rate(pitching(1.0, std::numeric_limits<double>::infinity())), InputReject::kNotFinite);
  ASSERT_EQ(inputs.on_body_rate(pitching(1.00, 0.1)), InputReject::kNone);
  ASSERT_EQ(inputs.on_body_rate(pitching(1.01, 0.2)), InputReject::kNone);
  EXPECT_EQ(inputs.on_body_rate(pitching(1.005, 0.3)), InputReject::kOutOfOrder);
  EXPECT_EQ(inputs.rejected(), 2u);
  ASSERT_NE(inputs.pitch_rate_rad_s(1.004), nullptr);
  EXPECT_EQ(inputs.pitch_rate_rad_s(1.004)->value, 0.1);
  EXPECT_EQ(inputs.pitch_rate_rad_s(1.006)->value, 0.2);
  EXPECT_EQ(inputs.pitch_rate_rad_s(1.01 + 1.1 * config.timeouts.align_tolerance_s), nullptr);
  EXPECT_EQ(inputs.pitch_rate_rad_s(1.01)->sigma, 0.0) << "an unknown sigma is 0";
  inputs.on_ground_speed(vehicle_speed(1.01, 0.1));
  EXPECT_EQ(inputs.stale_inputs(1.02), 0);
  inputs.on_ground_speed(vehicle_speed(1.01 + 2 * config.timeouts.input_stale_s, 0.1));
  EXPECT_EQ(inputs.stale_inputs(1.01 + 2 * config.timeouts.input_stale_s), kInputBodyRate);
}

TEST_F(RobotInputsTest, TheDistanceTravelledIsTheSpeedIntegratedOverMessagesWithoutGaps) {
  // Trapezoids between consecutive messages; a gap beyond input_stale_s
  // adds nothing (the vehicle's motion there is unknown), nor does a reset.
  inputs.on_ground_speed(vehicle_speed(1.00, 0.10));
  inputs.on_ground_speed(vehicle_speed(1.10, 0.30));
  EXPECT_NEAR(inputs.distance_travelled_m(), 0.1 * 0.2, kTol);
  inputs.on_ground_speed(vehicle_speed(1.10 + 2.0 * config.timeouts.input_stale_s, 0.30));
  EXPECT_NEAR(inputs.distance_travelled_m(), 0.02, kTol);
  ground_speed_t sideways = vehicle_speed(1.20 + 2.0 * config.timeouts.input_stale_s, 0.0);
  sideways.v_y_m_s = 0.3;  // crabbing: the speed over ground, not its x
  inputs.on_ground_speed(sideways);
  EXPECT_NEAR(inputs.distance_travelled_m(), 0.02 + 0.1 * 0.3, kTol);
  inputs.reset();
  EXPECT_NEAR(inputs.distance_travelled_m(), 0.05, kTol);
}

TEST(SampleAligner, HoldsAMeasurementUntilTheGroundSpeedOfItsTimeHasCome) {
  SampleAligner a;
  drivers::WheelMeasurement m, out, early;
  constexpr double kWait_s = 0.03;
  constexpr double kJustPast_s = 1e-9;  ///< 10.004 + 0.03 - 10.004 rounds below 0.03
  m.time_s = 10.004;
  EXPECT_FALSE(a.push(m, &early));
  EXPECT_FALSE(a.pop_ready(10.0, 10.004, kWait_s, &out)) << "the newest speed is older than it";
  EXPECT_TRUE(a.pop_ready(10.01, 10.01, kWait_s, &out)) << "the speed after it has come";
  EXPECT_EQ(out.time_s, 10.004);
  a.push(m, &early);
  EXPECT_FALSE(a.pop_ready(10.0, 10.004 + 0.9 * kWait_s, kWait_s, &out));
  EXPECT_TRUE(a.pop_ready(10.0, 10.004 + kWait_s + kJustPast_s, kWait_s, &out)) << "waited long enough: it goes with the speed there is";
  for (std::size_t i = 0; i < SampleAligner::kCapacity; ++i) {
    m.time_s = 20.0 + 1e-3 * static_cast<double>(i);
    EXPECT_FALSE(a.push(m, &early));
  }
  m.time_s = 30.0;
  EXPECT_TRUE(a.push(m, &early)) << "full: the oldest goes out first";
  EXPECT_EQ(early.time_s, 20.0);
  EXPECT_EQ(a.overflows(), 1u);
  EXPECT_EQ(a.size(), SampleAligner::kCapacity);
}

TEST(SampleAverager, MeansTheBlockAndShrinksStatedSigmaBySqrtN) {
  SampleAverager avg(0.1);
  WheelSample s, out;
  constexpr int kSamples = 10;  // t = 0.00 .. 0.09: the block [0, 0.1); the sample at 0.1 closes it
  int emitted = 0;
  for (int i = 0; i <= kSamples; ++i) {
    s = WheelSample{};
    s.fit.time_s = s.measurement.time_s = 0.01 * i;
    s.fit.slip = 0.1 + 0.01 * i;
    s.fit.load_N = 60.0;
    s.measurement.wheel_torque_Nm = 1.0 + 0.1 * i;
    s.velocity.v_x_m_s = 0.1;
    s.fit.set(static_cast<int>(Channel::kTorque), s.measurement.wheel_torque_Nm);
    s.fit.sigma[static_cast<std::size_t>(Channel::kTorque)] = 0.3;
    s.fit.has_sigma[static_cast<std::size_t>(Channel::kTorque)] = true;
    emitted += avg.add(s, &out) ? 1 : 0;
  }
  ASSERT_EQ(emitted, 1);
  EXPECT_NEAR(out.fit.slip, 0.145, kTol);
  EXPECT_NEAR(out.fit.value[static_cast<std::size_t>(Channel::kTorque)], 1.45, kTol);
  EXPECT_NEAR(out.measurement.wheel_torque_Nm, 1.45, kTol);
  EXPECT_NEAR(out.velocity.v_x_m_s, 0.1, kTol);
  EXPECT_DOUBLE_EQ(out.fit.load_N, 60.0);
  EXPECT_NEAR(out.fit.sigma[static_cast<std::size_t>(Channel::kTorque)], 0.3 / std::sqrt(kSamples), kTol);
  EXPECT_DOUBLE_EQ(out.fit.time_s, 0.09);
  SampleAverager passthrough;
  EXPECT_TRUE(passthrough.add(s, &out));
  EXPECT_EQ(out.fit.slip, s.fit.slip);
}

TEST_F(RobotInputsTest, TheSampleCarriesItsInputNoiseFromTheMessagesAndTheConfig) {
  // Issue 16: the ground speed's sigma reaches slip (eq 20) and slip angle;
  // the encoder's from [noise]; the load's from WTIM_WHEEL_LOAD.
  config.noise.input.omega_std_rad_s = 0.05;
  ground_speed_t g = vehicle_speed(3.0, 0.1);
  g.sigma_m_s = 0.002;
  inputs.on_ground_speed(g);
  wheel_load_t load{};
  load.utime = s_to_utime(3.0);
  load.num_wheels = static_cast<std::int8_t>(config.wheels.num_wheels);
  for (std::size_t w = 0; w < config.wheels.num_wheels; ++w) {
    load.normal_load_N[w] = 60.0;
    load.sigma_N[w] = 1.5;
    load.valid[w] = true;
  }
  ASSERT_EQ(inputs.on_wheel_load(load), InputReject::kNone);
  drivers::WheelMeasurement m;
  m.wheel_index = 0;
  m.time_s = 3.0;
  const double r = config.model.params.radius_m();
  m.wheel_speed_rad_s = 0.1 / (r * (1.0 - 0.3));
  WheelSample s = build_sample(m, inputs, config, false);
  set_input_noise(config, &s);  // a block of one sample
  using estimator::Input;
  EXPECT_NEAR(s.fit.input_sigma[static_cast<std::size_t>(Input::kSlip)],
              estimator::slip_sigma_from_speeds(m.wheel_speed_rad_s, 0.1, r, 0.05, 0.002), kTol);
  EXPECT_NEAR(s.fit.input_sigma[static_cast<std::size_t>(Input::kSlipAngle)], 0.002 / 0.1, kTol);
  EXPECT_EQ(s.fit.input_sigma[static_cast<std::size_t>(Input::kLoad)], 1.5);
  EXPECT_FALSE(s.flags & kFlagLoadFromConfig);
}

// Issue 16: a wheel's own encoder and current noise, from its drivetrain
// table, override [noise]; the torque's sigma follows the current through
// K_t, the gear and the efficiency, as the drivers convert the current.
TEST_F(RobotInputsTest, AWheelsOwnSensorNoiseOverridesTheConfigs) {
  config.noise.input.omega_std_rad_s = 0.05;
  config.sensor_noise[1] = {0.2, 0.5};
  inputs.on_ground_speed(vehicle_speed(3.0, 0.1));
  const double r = config.model.params.radius_m();
  const auto sample_of = [&](std::uint8_t wheel) {
    drivers::WheelMeasurement m;
    m.wheel_index = wheel;
    m.time_s = 3.0;
    m.wheel_speed_rad_s = 0.1 / (r * (1.0 - 0.3));
    m.wheel_torque_Nm = 1.5;  // driving
    WheelSample s = build_sample(m, inputs, config, false);
    set_input_noise(config, &s);
    return s;
  };
  const WheelSample own = sample_of(1), shared = sample_of(0);
  using estimator::Input;
  const double omega = 0.1 / (r * 0.7);
  const double speed_std = config.noise.input.ground_speed_std_m_s;
  EXPECT_NEAR(own.fit.input_sigma[static_cast<std::size_t>(Input::kSlip)],
              estimator::slip_sigma_from_speeds(omega, 0.1, r, 0.2, speed_std), kTol);
  EXPECT_NEAR(shared.fit.input_sigma[static_cast<std::size_t>(Input::kSlip)],
              estimator::slip_sigma_from_speeds(omega, 0.1, r, 0.05, speed_std), kTol);
  const drivers::DrivetrainConfig& d = config.wheels.wheels[1].drivetrain;
  const auto torque = static_cast<std::size_t>(Channel::kTorque);
  EXPECT_TRUE(own.fit.has_sigma[torque]);
  EXPECT_NEAR(own.fit.sigma[torque], 0.5 * d.torque_constant_Nm_per_A * d.gear_ratio * d.efficiency, kTol);
  EXPECT_FALSE(shared.fit.has_sigma[torque]);  // [noise] torque_std_Nm, or a robust estimate, in the estimator
}

TEST(SampleAverager, ABlocksInputNoiseAveragesAsItsSourcesDo) {
  // Ten CAN samples on two ground-speed messages: the encoder's noise is
  // white per sample (/ sqrt 10), the speed's per message (/ sqrt 2).
  NodeConfig config = test::sim_config();
  config.noise.input.omega_std_rad_s = 0.05;
  const double r = config.model.params.radius_m();
  SampleAverager avg(0.1);
  WheelSample s, out;
  constexpr int kSamples = 10;
  int emitted = 0;
  for (int i = 0; i <= kSamples; ++i) {
    s = WheelSample{};
    s.fit.time_s = s.measurement.time_s = 0.01 * i;
    s.fit.load_N = 60.0;
    s.fit.omega_rad_s = 1.5;
    s.velocity = {0.1, 0.0, 0.002, i < 5 ? 0.0 : 0.05};
    s.load_sigma_N = 1.0;
    s.load_message_time_s = 0.02 * (i / 2);  // a load message every other sample: 5 in the block
    s.fit.set(static_cast<int>(Channel::kTorque), 1.0);
    emitted += avg.add(s, &out) ? 1 : 0;
  }
  ASSERT_EQ(emitted, 1);
  EXPECT_EQ(out.block_samples, kSamples);
  EXPECT_EQ(out.block_speed_messages, 2);
  EXPECT_EQ(out.block_load_messages, 5);
  set_input_noise(config, &out);
  EXPECT_NEAR(out.fit.input_sigma[static_cast<std::size_t>(estimator::Input::kSlip)],
              estimator::slip_sigma_from_speeds(1.5, 0.1, r, 0.05 / std::sqrt(10.0), 0.002 / std::sqrt(2.0)), kTol);
  // The load's per message (/ sqrt 5): a block mean once stated the sigma of
  // one message, and with the load exact in the fit (sample_cost.h) that
  // freed the rover's sinkages by sqrt(10) more than its load cell allows.
  EXPECT_NEAR(out.fit.input_sigma[static_cast<std::size_t>(estimator::Input::kLoad)], 1.0 / std::sqrt(5.0), kTol);
}

TEST(SampleAverager, AStaticSplitsLoadSigmaDoesNotAverageOut) {
  NodeConfig config = test::sim_config();
  config.noise.input.load_std_N = 5.0;
  SampleAverager avg(0.1);
  WheelSample s, out;
  for (int i = 0; i <= 10; ++i) {
    s = WheelSample{};
    s.fit.time_s = s.measurement.time_s = 0.01 * i;
    s.fit.load_N = 60.0;
    s.fit.omega_rad_s = 1.5;
    s.velocity = {0.1, 0.0, 0.002, 0.0};
    s.fit.set(static_cast<int>(Channel::kTorque), 1.0);
    avg.add(s, &out);
  }
  set_input_noise(config, &out);
  EXPECT_EQ(out.fit.input_sigma[static_cast<std::size_t>(estimator::Input::kLoad)], 5.0);
}

}  // namespace
}  // namespace wtim::node
