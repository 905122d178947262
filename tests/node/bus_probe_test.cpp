// wtim-node --probe's analysis: what the bus carries, by node and message
// type, against what the config needs.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include "node_test_support.h"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/node/bus_probe.h"

namespace wtim::node {
namespace {

using drivers::odrive::Command;

drivers::CanFrame odrive_frame(int node, Command cmd, std::int64_t t_ns) {
  drivers::CanFrame f;
  f.id = static_cast<std::uint32_t>(node << 5) | static_cast<std::uint32_t>(cmd);
  f.len = 8;
  f.timestamp_ns = t_ns;
  return f;
}

/// One second of every wheel's cyclic messages at 100 Hz, but `skip` (node, command).
void drive_the_bus(BusProbe* p, const NodeConfig& c, int skip_node = -1, Command skip = Command::kHeartbeat) {
  for (int k = 0; k < 100; ++k) {
    const std::int64_t t = 1'000'000'000LL + k * 10'000'000LL;
    for (std::size_t w = 0; w < c.wheels.num_wheels; ++w) {
      const int node = c.wheels.wheels[w].node_id;
      for (Command cmd : {Command::kHeartbeat, Command::kGetEncoderEstimates, Command::kGetIq}) {
        if (node == skip_node && cmd == skip) continue;
        p->add(odrive_frame(node, cmd, t));
      }
    }
  }
}

TEST(BusProbe, EveryNeededMessageAtItsRateIsComplete) {
  NodeConfig c = test::sim_config();
  c.can.request_iq_hz = 0.0;  // Iq must come cyclically
  BusProbe p(c);
  drive_the_bus(&p, c);
  EXPECT_TRUE(p.complete());
  const nlohmann::json r = p.report(1.0);
  EXPECT_TRUE(r["missing"].empty()) << r.dump(2);
  EXPECT_EQ(r["expected"].size(), 3 * c.wheels.num_wheels);
  const std::string node = std::to_string(c.wheels.wheels[0].node_id);
  ASSERT_TRUE(r["nodes"].contains(node));
  for (const auto& m : r["nodes"][node]) EXPECT_NEAR(m["rate_hz"].get<double>(), 100.0, 1e-6) << m.dump();
  EXPECT_EQ(r["bus"]["state"], "error_active");
}

TEST(BusProbe, ReportsTheControllersErrorCountersFromErrorFrames) {
  const NodeConfig c = test::sim_config();
  BusProbe p(c);
  EXPECT_TRUE(p.report(1.0)["bus"]["tx_error_count"].is_null()) << "none seen yet";
  drivers::CanFrame e;
  e.error = true;
  e.len = CAN_ERR_DLC;
  e.id = CAN_ERR_CRTL | CAN_ERR_CNT;
  e.data[1] = CAN_ERR_CRTL_TX_WARNING;
  e.data[6] = 97;  // tx
  e.data[7] = 12;  // rx
  p.add(e);
  const nlohmann::json r = p.report(1.0);
  EXPECT_EQ(r["bus"]["tx_error_count"], 97) << r.dump(2);
  EXPECT_EQ(r["bus"]["rx_error_count"], 12);
  EXPECT_EQ(r["bus"]["error_frames"], 1);
}

TEST(BusProbe, AMissingMessageIsNamedWithItsWheelAndNode) {
  NodeConfig c = test::sim_config();
  c.can.request_iq_hz = 0.0;
  BusProbe p(c);
  const int node = c.wheels.wheels[2].node_id;
  drive_the_bus(&p, c, node, Command::kGetIq);
  EXPECT_FALSE(p.complete());
  const nlohmann::json r = p.report(1.0);
  ASSERT_EQ(r["missing"].size(), 1u) << r.dump(2);
  EXPECT_EQ(r["missing"][0]["node_id"], node);
  EXPECT_EQ(r["missing"][0]["wheel"], c.wheels.wheels[2].wheel_index);
  EXPECT_EQ(r["missing"][0]["type"], "iq");
}

TEST(BusProbe, IqRequestedByTheNodeIsNotNeededOnTheBus) {
  NodeConfig c = test::sim_config();
  c.can.request_iq_hz = 100.0;
  BusProbe p(c);
  drive_the_bus(&p, c, c.wheels.wheels[0].node_id, Command::kGetIq);
  EXPECT_TRUE(p.complete()) << p.report(1.0).dump(2);
}

TEST(BusProbe, StrangersAndErrorFramesAreCountedApart) {
  NodeConfig c = test::sim_config();
  BusProbe p(c);
  p.add(odrive_frame(40, Command::kHeartbeat, 1));  // a node the config does not name
  drivers::CanFrame err;
  err.error = true;
  err.id = 0x004;  // CAN_ERR_CRTL
  err.len = 8;
  err.timestamp_ns = 2;
  p.add(err);
  const nlohmann::json r = p.report(0.1);
  EXPECT_TRUE(r["nodes"].contains("40"));
  EXPECT_EQ(r["other"][0]["type"], "error_frame");
  EXPECT_EQ(r["bus"]["frames"], 2);
  EXPECT_FALSE(p.complete());
}

}  // namespace
}  // namespace wtim::node
