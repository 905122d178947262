// The node's config: the built-in default loads, and every bad value is
// refused with an error that names its key.
#include <gtest/gtest.h>

#include "node_test_support.h"
#include "wtim/sim/sim_settings.h"

namespace wtim::node {
namespace {

using test::config_from_text;
using test::sim_config_text_with;

/// Expects `text` to be refused with a message containing `key` and `value`.
void expect_refused(const std::string& text, const std::string& key, const std::string& value) {
  try {
    (void)config_from_text(text);
    ADD_FAILURE() << "accepted a config with a bad '" << key << "'";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(key), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
  }
}

TEST(NodeConfig, TheBuiltInSimConfigLoads) {
  const NodeConfig c = test::sim_config();
  EXPECT_EQ(c.wheels.num_wheels, 4u);
  EXPECT_EQ(c.free.size(), 3);
  EXPECT_EQ(c.can.protocol, Protocol::kOdrive);
  EXPECT_DOUBLE_EQ(c.static_load_N[3], 79.36);
  EXPECT_DOUBLE_EQ(c.placement[1].y_m, -0.225);
  EXPECT_DOUBLE_EQ(c.wheels.wheels[2].drivetrain.gear_ratio, 20.0);
  EXPECT_DOUBLE_EQ(c.can.expected_frame_rate_hz, 210.0);
}

TEST(NodeConfig, BadValuesNameTheirKey) {
  expect_refused(sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [1, 2, 3, 400]"), "wheels.node_ids",
                 "400");
  expect_refused(sim_config_text_with("static_load_N = [50.0, 50.0, 79.36, 79.36]", "static_load_N = [64.68]"),
                 "wheels.static_load_N", "1");
  expect_refused(sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [1, 2, 3, 3]"), "wheels", "3");
  expect_refused(sim_config_text_with("static_load_N = [50.0, 50.0, 79.36, 79.36]", "static_load_N = [50.0, 50.0, 0.0, 79.36]"),
                 "wheels.static_load_N", "entry 2 must be > 0, got 0");
  expect_refused(sim_config_text_with("static_load_N = [50.0, 50.0, 79.36, 79.36]", "static_load_N = [50.0, -5.0, 79.36, 79.36]"),
                 "wheels.static_load_N", "got -5");
  // The key a config has (issue 14, item 12: the error named 'wheels.wheels.node_id').
  expect_refused(sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [1, 2, 3, 3]"), "'wheels.node_ids'",
                 "used by two wheels");
  expect_refused(sim_config_text_with("gear_ratio = 20.0", "gear_ratio = -2.0"), "drivetrain.gear_ratio", "-2");
  expect_refused(sim_config_text_with("protocol = \"odrive\"", "protocol = \"j1939\""), "can.protocol", "j1939");
  expect_refused(sim_config_text_with("free = \"c,phi,K\"", "free = \"c,psi\""), "node.free", "psi");
  expect_refused(sim_config_text_with("health_hz = 2.0", "health_hz = 0.0"), "node.health_hz", "0");
  expect_refused(sim_config_text_with("target_slip = 0.2", "target_slip = 1.5"), "node.target_slip", "1.5");
  // A drivetrain's sensor noise (issue 16): positive, and a current's only
  // where the torque comes from the current.
  expect_refused(sim_config_text_with("gear_ratio = 20.0", "gear_ratio = 20.0\nomega_std_rad_s = -0.1"),
                 "drivetrain.omega_std_rad_s", "-0.1");
  expect_refused(sim_config_text_with("torque_source = \"current\"", "torque_source = \"drive_estimate\"\ncurrent_std_A = 0.2"),
                 "drivetrain.current_std_A", "torque_source");
  const NodeConfig noisy = read_node_config(
      ConfigReader::from_string(sim_config_text_with("gear_ratio = 20.0", "gear_ratio = 20.0\nomega_std_rad_s = 0.02\ncurrent_std_A = 0.3"),
                                "noisy.toml"),
      "");
  EXPECT_EQ(noisy.sensor_noise[3].omega_std_rad_s, 0.02);
  EXPECT_EQ(noisy.sensor_noise[3].current_std_A, 0.3);
  expect_refused(sim_config_text_with("expected_frame_rate_hz = 210.0", "expected_frame_rate_hz = -5"),
                 "can.expected_frame_rate_hz", "-5");
  expect_refused(sim_config_text_with("expected_frame_rate_hz = 210.0", "receive_buffer_bytes = 1.5"),
                 "can.receive_buffer_bytes", "1.5");
}

TEST(NodeConfig, OdriveIdsStopAt63AndCanopenIdsStartAt1) {
  expect_refused(sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [0, 1, 2, 100]"), "wheels.node_ids",
                 "CAN Simple (ODrive) node id 0..63, got 100");
  EXPECT_NO_THROW(config_from_text(sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [0, 1, 2, 63]")));
  const std::string cia402 = "protocol = \"cia402\"\n[cia402]\nrated_current_A = 10\nrated_torque_Nm = 1\n"
                             "velocity_rad_s_per_unit = 0.1\nposition_rad_per_unit = 0.001";
  std::string t = sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [0, 1, 2, 3]");
  const std::string odrive = "protocol = \"odrive\"";
  t.replace(t.find(odrive), odrive.size(), cia402);
  expect_refused(t, "wheels.node_ids", "CANopen node id 1..127, got 0");
}

TEST(NodeConfig, PerWheelDirectionsAndNamedDrivetrains) {
  const NodeConfig c = config_from_text(test::mirrored_mixed_node_text());
  EXPECT_EQ(c.wheels.wheels[0].direction, -1);
  EXPECT_EQ(c.wheels.wheels[1].direction, 1);
  EXPECT_DOUBLE_EQ(c.wheels.wheels[1].drivetrain.gear_ratio, 20.0);
  EXPECT_DOUBLE_EQ(c.wheels.wheels[3].drivetrain.gear_ratio, 32.0);
  EXPECT_DOUBLE_EQ(c.wheels.wheels[2].drivetrain.efficiency, 0.8);
  EXPECT_DOUBLE_EQ(c.wheels.wheels[2].drivetrain.torque_constant_Nm_per_A, 0.05);
  // Without the lists, the one [drivetrain] serves every wheel, direction +1.
  const NodeConfig plain = test::sim_config();
  for (std::size_t i = 0; i < plain.wheels.num_wheels; ++i) {
    EXPECT_EQ(plain.wheels.wheels[i].direction, 1);
    EXPECT_DOUBLE_EQ(plain.wheels.wheels[i].drivetrain.gear_ratio, 20.0);
  }
}

TEST(NodeConfig, PerWheelHardwareErrorsNameTheKeyAndValue) {
  const std::string t = test::mirrored_mixed_node_text();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string u = t;
    const std::size_t at = u.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return u.replace(at, from.size(), to);
  };
  expect_refused(with("direction = [-1, 1, -1, 1]", "direction = [-1, 1, 0, 1]"), "wheels.direction",
                 "entry 2 must be 1 or -1, got 0");
  expect_refused(with("direction = [-1, 1, -1, 1]", "direction = [-1, 1]"), "wheels.direction", "got 2");
  expect_refused(with("\"rear\", \"rear\"]", "\"rear\", \"middle\"]"), "wheels.drivetrain",
                 "entry 3 names [drivetrains.middle], which is not in this config");
  expect_refused(with("\"rear\", \"rear\"]", "\"front\", \"front\"]"), "drivetrains.rear", "named by no wheel");
  expect_refused(with("\"front\", \"front\", \"rear\", \"rear\"]", "\"front\"]"), "wheels.drivetrain",
                 "one entry per wheel (4), got 1");
  expect_refused(with("gear_ratio = 32\n", "gear_ratio = 0.0\n"), "drivetrains.rear.gear_ratio", "must be > 0, got 0");
  expect_refused(with("efficiency = 0.8", "efficiency = 1.2"), "drivetrains.rear.efficiency", "(0, 1], got 1.2");
  expect_refused(with("efficiency = 0.8", "efficiency = 0.0"), "drivetrains.rear.efficiency", "(0, 1], got 0");
  expect_refused(with("efficiency = 0.8", "efficiency = -0.5"), "drivetrains.rear.efficiency", "(0, 1], got -0.5");
  expect_refused(with("torque_constant_Nm_per_A = 0.05", "torque_constant_Nm_per_A = 0.0"),
                 "drivetrains.rear.torque_constant_Nm_per_A", "must be > 0, got 0");
  expect_refused(with("torque_constant_Nm_per_A = 0.05", "torque_constant_Nm_per_A = -1"),
                 "drivetrains.rear.torque_constant_Nm_per_A", "got -1");
  expect_refused(with("[drivetrain]\n", "[drivetrain]\ngear_ratio = 20.0\n"), "drivetrain.gear_ratio", "is unused");
  expect_refused(sim_config_text_with("[wheels]\n", "[drivetrains.spare]\ngear_ratio = 3.0\n[wheels]\n"),
                 "drivetrains.spare", "named by no wheel");
}

TEST(NodeConfig, TheRobotTemplateLoadsAndStatesTheDefaults) {
  // data/node/robot.toml shows every optional key at its default: reading it
  // must give what leaving the keys out gives.
  const NodeConfig c = load_node_config(std::string(WTIM_SOURCE_DIR) + "/data/node/robot.toml");
  const NodeConfig d;
  const estimator::OnlineSettings o;
  EXPECT_EQ(c.sample_rate_hz, d.sample_rate_hz);
  EXPECT_EQ(c.rates.soil_estimate_hz, d.rates.soil_estimate_hz);
  EXPECT_EQ(c.rates.traction_ff_hz, d.rates.traction_ff_hz);
  EXPECT_EQ(c.rates.health_hz, d.rates.health_hz);
  EXPECT_EQ(c.timeouts.wheel_stale_s, d.timeouts.wheel_stale_s);
  EXPECT_EQ(c.timeouts.input_stale_s, d.timeouts.input_stale_s);
  EXPECT_EQ(c.timeouts.align_tolerance_s, d.timeouts.align_tolerance_s);
  EXPECT_EQ(c.timeouts.align_wait_s, d.timeouts.align_wait_s);
  EXPECT_EQ(c.feed_forward.target_slip, d.feed_forward.target_slip);
  EXPECT_EQ(c.feed_forward.slip_from, d.feed_forward.slip_from);
  EXPECT_EQ(c.feed_forward.slip_to, d.feed_forward.slip_to);
  EXPECT_EQ(c.can.request_iq_hz, d.can.request_iq_hz);
  EXPECT_EQ(c.can.expected_frame_rate_hz, d.can.expected_frame_rate_hz);
  EXPECT_EQ(c.can.receive_buffer_bytes, d.can.receive_buffer_bytes);
  EXPECT_EQ(c.wheels.max_pair_skew_s, d.wheels.max_pair_skew_s);
  EXPECT_EQ(c.wheels.torque_source, d.wheels.torque_source);
  EXPECT_EQ(c.online.window_capacity, o.window_capacity);
  EXPECT_EQ(c.online.min_samples, o.min_samples);
  EXPECT_EQ(c.online.min_samples_after_change, o.min_samples_after_change);
  EXPECT_EQ(c.online.converged_max_chi2_per_dof, o.converged_max_chi2_per_dof);
  EXPECT_EQ(c.online.solve_every_samples, o.solve_every_samples);
  EXPECT_EQ(c.online.solve_period_s, o.solve_period_s);
  EXPECT_EQ(c.online.budget.max_iterations, o.budget.max_iterations);
  EXPECT_EQ(c.online.budget.max_solver_time_s, o.budget.max_solver_time_s);
  EXPECT_EQ(c.online.budget.function_tolerance, o.budget.function_tolerance);
  EXPECT_EQ(c.online.acquisition_budget.max_iterations, o.acquisition_budget.max_iterations);
  EXPECT_EQ(c.online.acquisition_budget.max_solver_time_s, o.acquisition_budget.max_solver_time_s);
  EXPECT_EQ(c.online.gate.outlier_sigma, o.gate.outlier_sigma);
  EXPECT_EQ(c.online.gate.max_load_N, o.gate.max_load_N);
  EXPECT_EQ(c.online.change.false_alarms_per_hour, o.change.false_alarms_per_hour);
  EXPECT_EQ(c.online.change.exceed_probability, o.change.exceed_probability);
  EXPECT_EQ(c.online.residual.huber_threshold, o.residual.huber_threshold);
  EXPECT_EQ(c.online.multi_start, o.multi_start);
  EXPECT_EQ(c.online.sandwich, o.sandwich);
  EXPECT_EQ(c.real_time.estimation_nice, d.real_time.estimation_nice);
  const ModelOptions m;
  EXPECT_EQ(c.model.options.slip_definition, m.slip_definition);
  EXPECT_EQ(c.model.options.grid.theta_nodes, m.grid.theta_nodes);
  EXPECT_EQ(c.model.options.grid.y_nodes, m.grid.y_nodes);
  const ChannelNames names;
  for (const LcmChannelInfo& info : kLcmChannelInfo) EXPECT_EQ(c.channels.of(info.id), names.of(info.id)) << info.key;
  EXPECT_EQ(c.wheels.wheels[0].direction, -1);
  EXPECT_EQ(c.wheels.wheels[1].direction, 1);
}

TEST(NodeConfig, ChannelNamesDefaultAndCanBeRenamed) {
  EXPECT_EQ(test::sim_config().channels.of(LcmChannel::kSoilEstimate), "WTIM_SOIL_ESTIMATE");
  const NodeConfig c = config_from_text(sim_config_text_with(
      "[node]\n", "[channels]\nsoil_estimate = \"ROVER1_SOIL\"\nground_speed = \"ROVER1_SPEED\"\n[node]\n"));
  EXPECT_EQ(c.channels.of(LcmChannel::kSoilEstimate), "ROVER1_SOIL");
  EXPECT_EQ(c.channels.of(LcmChannel::kGroundSpeed), "ROVER1_SPEED");
  EXPECT_EQ(c.channels.of(LcmChannel::kHealth), "WTIM_HEALTH");
  expect_refused(sim_config_text_with("[node]\n", "[channels]\nhealth = \"WTIM_SOIL_ESTIMATE\"\n[node]\n"),
                 "channels.health", "is also channels.soil_estimate");
  expect_refused(sim_config_text_with("[node]\n", "[channels]\nhealth = \"\"\n[node]\n"), "channels.health",
                 "must name an LCM channel");
  expect_refused(sim_config_text_with("[node]\n", "[channels]\nhealt = \"X\"\n[node]\n"), "channels.healt", "");
  expect_refused(sim_config_text_with("[node]\n", "[channels]\nhealth = \"ROVER.1\"\n[node]\n"), "channels.health",
                 "only letters, digits and '_'");
}

TEST(SimSettings, TheSimTableIsTheSimTargetsToRead) {
  // The node delegates [sim]: it accepts any key there, and wtim::sim, which
  // knows the plant, reads and checks the table.
  const std::string text = sim_config_text_with("[sim]\n", "[sim]\nbogus = 1\n");
  EXPECT_NO_THROW(config_from_text(text));
  try {
    sim::read_sim_settings(ConfigReader::from_string(text, "sim.toml"), "/base");
    ADD_FAILURE() << "accepted sim.bogus";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'sim.bogus' is not a known setting"), std::string::npos) << e.what();
  }
  const sim::SimSettings s = sim::read_sim_settings(ConfigReader::from_string(sim_config_text_with("", ""), "sim.toml"), "/base");
  EXPECT_EQ(s.plant_path, "/base/../plant/rover4_rear_heavy.toml");
  EXPECT_TRUE(s.ground_speed_from_plant);
  const auto lcm = sim::read_sim_settings(
      ConfigReader::from_string(sim_config_text_with("[sim]\n", "[sim]\nground_speed = \"lcm\"\n"), "sim.toml"), "/base");
  EXPECT_FALSE(lcm.ground_speed_from_plant);
  EXPECT_THROW(sim::read_sim_settings(
                   ConfigReader::from_string(sim_config_text_with("[sim]\n", "[sim]\nground_speed = \"wheels\"\n"), "sim.toml"),
                   "/base"),
               ConfigError);
  EXPECT_THROW(sim::read_sim_settings(ConfigReader::from_string("[node]\n", "x.toml"), "/base"), ConfigError);
}

TEST(NodeConfig, UnknownKeysAreRefused) {
  expect_refused(sim_config_text_with("[node]\n", "[node]\nhealth_rate = 3\n"), "node.health_rate", "");
}

TEST(NodeConfig, Cia402NeedsItsScaling) {
  expect_refused(sim_config_text_with("protocol = \"odrive\"", "protocol = \"cia402\""), "cia402.rated_current_A", "");
  const NodeConfig c = config_from_text(sim_config_text_with(
      "protocol = \"odrive\"", "protocol = \"cia402\"\n[cia402]\nrated_current_A = 10\nrated_torque_Nm = 1\n"
                               "velocity_rad_s_per_unit = 0.10471975511965977\nposition_rad_per_unit = 0.001"));
  EXPECT_EQ(c.can.protocol, Protocol::kCia402);
  EXPECT_GT(c.can.cia402.num_tpdos, 0);
}

}  // namespace
}  // namespace wtim::node
