// The fast path allocates nothing: 10^4 raw samples through FeedForwardPath
// (table lookup per wheel, the message, the latency histograms) after a
// warm-up, under the malloc hook.  The table is built before, as the
// estimation thread builds it.
#include <gtest/gtest.h>

#include "allocation_hook.h"
#include "wtim/node/fast_path.h"

namespace wtim::node {
namespace {

TEST(FastPathAllocation, ASampleInAMessageOutAllocatesNothing) {
  const NodeConfig config = load_node_config(std::string(WTIM_SOURCE_DIR) + "/data/node/sim.toml");
  FeedForwardInputs inputs(config);
  estimator::FitModel model{config.model.params, config.model.options, config.free, {}};
  std::array<double, estimator::kMaxFreeParams> theta{};
  for (int i = 0; i < config.free.size(); ++i) theta[static_cast<std::size_t>(i)] = config.model.params[config.free.id(i)];
  estimator::EstimateView view;
  view.model = &model;
  view.theta_si = theta.data();
  view.covariance_si = Eigen::MatrixXd::Identity(config.free.size(), config.free.size()) * 1e-6;
  ASSERT_TRUE(inputs.table().back().build(view, feed_forward_grid(config)));
  inputs.table().publish();

  FeedForwardPath path(config, &inputs);
  drivers::WheelMeasurement m;
  traction_ff_t out;
  int made = 0;
  const auto run = [&](int n) {
    for (int i = 0; i < n; ++i) {
      m.wheel_index = static_cast<std::uint8_t>(i % config.wheels.num_wheels);
      m.time_s = 1.7e9 + 0.0025 * i;
      if (path.on_sample(m, m.time_s + 1e-4, &out)) {
        path.published(out, m.time_s + 2e-4);
        ++made;
      }
    }
  };
  run(100);
  long allocations = 0;
  {
    test::CountAllocations guard;
    run(10000);
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(made, 10100);
  EXPECT_TRUE(out.valid[0]);
}

}  // namespace
}  // namespace wtim::node
