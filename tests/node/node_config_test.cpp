// The node's config: the built-in default loads, and every bad value is
// refused with an error that names its key.
#include <gtest/gtest.h>

#include "node_test_support.h"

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
  EXPECT_FALSE(c.sim_plant_path.empty());
  EXPECT_DOUBLE_EQ(c.wheels.wheels[2].drivetrain.gear_ratio, 20.0);
  EXPECT_DOUBLE_EQ(c.can.expected_frame_rate_hz, 210.0);
}

TEST(NodeConfig, BadValuesNameTheirKey) {
  expect_refused(sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [1, 2, 3, 400]"), "wheels.node_ids",
                 "400");
  expect_refused(sim_config_text_with("static_load_N = [50.0, 50.0, 79.36, 79.36]", "static_load_N = [64.68]"),
                 "wheels.static_load_N", "1");
  expect_refused(sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [1, 2, 3, 3]"), "wheels", "3");
  // The key a config has (issue 14, item 12: the error named 'wheels.wheels.node_id').
  expect_refused(sim_config_text_with("node_ids      = [1, 2, 3, 4]", "node_ids = [1, 2, 3, 3]"), "'wheels.node_ids'",
                 "used by two wheels");
  expect_refused(sim_config_text_with("gear_ratio = 20.0", "gear_ratio = -2.0"), "drivetrain.gear_ratio", "-2");
  expect_refused(sim_config_text_with("protocol = \"odrive\"", "protocol = \"j1939\""), "can.protocol", "j1939");
  expect_refused(sim_config_text_with("free = \"c,phi,K\"", "free = \"c,psi\""), "node.free", "psi");
  expect_refused(sim_config_text_with("health_hz = 2.0", "health_hz = 0.0"), "node.health_hz", "0");
  expect_refused(sim_config_text_with("target_slip = 0.2", "target_slip = 1.5"), "node.target_slip", "1.5");
  expect_refused(sim_config_text_with("expected_frame_rate_hz = 210.0", "expected_frame_rate_hz = -5"),
                 "can.expected_frame_rate_hz", "-5");
  expect_refused(sim_config_text_with("expected_frame_rate_hz = 210.0", "receive_buffer_bytes = 1.5"),
                 "can.receive_buffer_bytes", "1.5");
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
