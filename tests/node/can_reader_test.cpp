// The CAN reader thread's own duties besides reading: RTR requests for Iq
// when the drives do not send it cyclically, and frames queued to send.
#include <gtest/gtest.h>

#include <chrono>
#include <map>
#include <thread>

#include "node_test_support.h"
#include "wtim/drivers/fd_transport.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/node/can_reader.h"

namespace wtim::node {
namespace {

struct Bus {
  drivers::UniqueFd a, b;
  std::unique_ptr<drivers::FdTransport> node_end, far_end;
  Bus() {
    int err = 0;
    EXPECT_TRUE(drivers::make_seqpacket_pair(a, b, err)) << err;
    node_end = std::make_unique<drivers::FdTransport>(std::move(a));
    far_end = std::make_unique<drivers::FdTransport>(std::move(b));
  }
  /// Every frame the node has sent so far.
  std::vector<drivers::CanFrame> sent() {
    std::vector<drivers::CanFrame> out;
    drivers::CanFrame f;
    while (far_end->read(f).status == drivers::ReadStatus::kFrame) out.push_back(f);
    return out;
  }
};

TEST(CanReader, RequestsIqFromEveryWheelWhenConfigured) {
  NodeConfig config = test::sim_config();
  config.can.request_iq_hz = 50.0;
  Bus bus;
  CanReader reader(config, bus.node_end.get());
  ASSERT_TRUE(reader.start());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  reader.stop();  // no round is cut in half by the read below
  const std::vector<drivers::CanFrame> sent = bus.sent();
  std::map<std::uint8_t, int> per_node;
  for (const drivers::CanFrame& f : sent) {
    ASSERT_TRUE(f.remote) << "only RTR requests are sent";
    EXPECT_EQ(drivers::odrive::command_of(f.id), static_cast<std::uint8_t>(drivers::odrive::Command::kGetIq));
    EXPECT_EQ(f.len, drivers::odrive::kPayloadBytes);
    ++per_node[drivers::odrive::node_of(f.id)];
  }
  ASSERT_EQ(per_node.size(), config.wheels.num_wheels);
  for (std::size_t w = 0; w < config.wheels.num_wheels; ++w) {
    EXPECT_GE(per_node[config.wheels.wheels[w].node_id], 1) << "node " << int(config.wheels.wheels[w].node_id);
  }
  // Rounds go out together: every node was asked equally often.
  EXPECT_EQ(per_node.begin()->second, per_node.rbegin()->second);
}

TEST(CanReader, SendsNothingUnaskedAndWhatIsQueued) {
  const NodeConfig config = test::sim_config();  // request_iq_hz = 0: the drives send Iq cyclically
  Bus bus;
  CanReader reader(config, bus.node_end.get());
  ASSERT_TRUE(reader.start());
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_TRUE(bus.sent().empty());
  drivers::CanFrame cmd;
  ASSERT_TRUE(drivers::odrive::encode_set_input_vel(3, 1.5F, 0.0F, cmd));
  ASSERT_TRUE(reader.send(cmd));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  reader.stop();
  const std::vector<drivers::CanFrame> sent = bus.sent();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].id, cmd.id);
  EXPECT_EQ(sent[0].data, cmd.data);
  EXPECT_EQ(reader.counters().send_failures, 0u);
}

}  // namespace
}  // namespace wtim::node
