// The node's LCM side on renamed channels ([channels], channel_names.h):
// it publishes on the configured names and takes inputs only from them.
// memq:// keeps it in one process, with no network.
#include <gtest/gtest.h>

#include <vector>

#include "pipeline.h"
#include "wtim/node/lcm_bus.h"

namespace wtim::node {
namespace {

ChannelNames renamed() {
  ChannelNames n;
  n.set(LcmChannel::kSoilEstimate, "ROVER1_SOIL");
  n.set(LcmChannel::kGroundSpeed, "ROVER1_SPEED");
  return n;
}

TEST(LcmBus, PublishesOnTheConfiguredChannelNames) {
  LcmBus bus;
  std::string error;
  ASSERT_TRUE(bus.open("memq://", renamed(), &error)) << error;
  // liblcm's C subscription: lcm-cpp's member-function one trips UBSan's
  // vptr check inside lcm-cpp-impl.hpp under ./dev.sh sanitize.
  std::vector<std::string> heard;
  lcm_subscribe(
      bus.lcm().getUnderlyingLCM(), ".*",
      [](const lcm_recv_buf_t*, const char* channel, void* user) {
        static_cast<std::vector<std::string>*>(user)->push_back(channel);
      },
      &heard);
  bus.publish(soil_estimate_t{});
  bus.publish(health_t{});
  while (bus.lcm().handleTimeout(0) > 0) {
  }
  EXPECT_EQ(heard, (std::vector<std::string>{"ROVER1_SOIL", "WTIM_HEALTH"}));
}

TEST(LcmBus, TakesInputsOnlyFromTheConfiguredChannelNames) {
  NodeConfig config = test::sim_config();
  config.channels = renamed();
  test::Recorder out;
  EstimationLoop loop;
  std::string error;
  ASSERT_TRUE(loop.init(config, &out, &error)) << error;
  ground_speed_t m{};
  m.num_wheels = 0;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_GT(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())), 0);
  EXPECT_EQ(dispatch_input(config.channels, "ROVER1_SPEED", bytes.data(), bytes.size(), &loop), DispatchResult::kHandled);
  EXPECT_EQ(dispatch_input(config.channels, "WTIM_GROUND_SPEED", bytes.data(), bytes.size(), &loop),
            DispatchResult::kNotAnInput)
      << "the default name is no input once renamed";
}

}  // namespace
}  // namespace wtim::node
