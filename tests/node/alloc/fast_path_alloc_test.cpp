// The fast path allocates nothing: 10^4 raw samples through FeedForwardPath
// (table lookup per wheel, the message, the latency histograms) after a
// warm-up, under the malloc hook; then the same through the wtim-ff thread
// and its LCM publication.  The table is built before, as the
// estimation thread builds it.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "allocation_hook.h"
#include "wtim/node/fast_path.h"
#include "wtim/node/lcm_bus.h"

namespace wtim::node {
namespace {

constexpr int kWarmupSamples = 100;
constexpr int kMeasuredSamples = 10000;
constexpr double kSamplePeriod_s = 0.0025;  ///< four wheels at 100 Hz

/// The sim config's inputs with a published table at its own soil.
void publish_table(const NodeConfig& config, FeedForwardInputs* inputs) {
  estimator::FitModel model{config.model.params, config.model.options, config.free, {}};
  std::array<double, estimator::kMaxFreeParams> theta{};
  for (int i = 0; i < config.free.size(); ++i) theta[static_cast<std::size_t>(i)] = config.model.params[config.free.id(i)];
  estimator::EstimateView view;
  view.model = &model;
  view.theta_si = theta.data();
  view.covariance_si = Eigen::MatrixXd::Identity(config.free.size(), config.free.size()) * 1e-6;
  ASSERT_TRUE(inputs->table().back().build(view, feed_forward_grid(config)));
  inputs->table().publish();
}

drivers::WheelMeasurement sample(const NodeConfig& config, int i) {
  drivers::WheelMeasurement m;
  m.wheel_index = static_cast<std::uint8_t>(i % config.wheels.num_wheels);
  m.time_s = 1.7e9 + kSamplePeriod_s * i;
  return m;
}

TEST(FastPathAllocation, ASampleInAMessageOutAllocatesNothing) {
  const NodeConfig config = load_node_config(std::string(WTIM_SOURCE_DIR) + "/data/node/sim.toml");
  FeedForwardInputs inputs(config);
  ASSERT_NO_FATAL_FAILURE(publish_table(config, &inputs));

  FeedForwardPath path(config, &inputs);
  drivers::WheelMeasurement m;
  traction_ff_t out;
  int made = 0;
  const auto run = [&](int n) {
    for (int i = 0; i < n; ++i) {
      m = sample(config, i);
      if (path.on_sample(m, m.time_s + 1e-4, &out)) {
        path.published(out, m.time_s + 2e-4);
        ++made;
      }
    }
  };
  run(kWarmupSamples);
  long allocations = 0;
  {
    test::CountAllocations guard;
    run(kMeasuredSamples);
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(made, kWarmupSamples + kMeasuredSamples);
  EXPECT_TRUE(out.valid[0]);
}

// The whole fast path as the node runs it: samples offered from another
// thread, the wtim-ff thread looking up, encoding and publishing through
// LCM's udpm, with the hook counting every thread.  udpm needs a multicast
// route, so ctest runs this in a private network namespace with
// WTIM_FF_ALLOC_URL set (node_alloc.fast_path_thread_udpm); LCM's file and
// memq providers cannot stand in: they allocate per message themselves.
TEST(FastPathAllocation, TheFastPathThreadPublishesWithoutAllocating) {
  const char* url = std::getenv("WTIM_FF_ALLOC_URL");
  if (url == nullptr) GTEST_SKIP() << "needs udpm: run by ctest as node_alloc.fast_path_thread_udpm";
  const NodeConfig config = load_node_config(std::string(WTIM_SOURCE_DIR) + "/data/node/sim.toml");
  FeedForwardInputs inputs(config);
  ASSERT_NO_FATAL_FAILURE(publish_table(config, &inputs));
  LcmFeedForwardSink sink;
  std::string error;
  ASSERT_TRUE(sink.open(url, config.channels, &inputs, config.wheels.num_wheels, &error)) << error;
  FastPathThread thread(config, &inputs, &sink);
  ASSERT_TRUE(thread.start());
  const auto offer_and_wait = [&](int first, int n) {
    const std::uint64_t base = sink.published();
    const auto done = [&] { return sink.published() - base; };
    for (int k = 0; k < n; ++k) {
      thread.offer(sample(config, first + k));
      // The queue is bounded: let the thread keep up, as it does at 400 samples/s.
      while (static_cast<std::uint64_t>(k + 1) - done() > FastPathThread::kQueueCapacity / 2) std::this_thread::yield();
    }
    for (int ms = 0; ms < 5000 && done() < static_cast<std::uint64_t>(n); ++ms) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  };
  offer_and_wait(0, kWarmupSamples);
  long allocations = 0;
  {
    test::CountAllocations guard;
    offer_and_wait(kWarmupSamples, kMeasuredSamples);
    allocations = guard.count();
  }
  thread.stop();
  const FastPathSummary s = thread.summary();
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(s.queue_overflows, 0u);
  EXPECT_EQ(s.publish_failures, 0u);
  EXPECT_EQ(sink.published(), static_cast<std::uint64_t>(kWarmupSamples + kMeasuredSamples));
}

}  // namespace
}  // namespace wtim::node
