// The fast path's table against the direct feed-forward it interpolates: at
// every node exact, between nodes within a stated interpolation error, and
// never an extrapolation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "feed_forward_estimate.h"
#include "wtim/estimator/feed_forward_table.h"

namespace wtim::estimator {
namespace {

/// Interpolation error allowed at the midpoints of the default-sized grid
/// (9 loads over 0.5-1.5x, 23 slips over 0.02-0.9): the value to 1 % of the
/// quantity's range over the grid, its sigma to 5 % of the sigma's.  Midpoints
/// are where linear interpolation errs most.
constexpr double kValueTolerance = 0.01;
constexpr double kSigmaTolerance = 0.05;

using Estimate = test::Fjs1Estimate;

FeedForwardGrid grid() {
  FeedForwardGrid g;
  g.load_min_N = 32.0;
  g.load_max_N = 97.0;
  return g;
}

double node_at(double from, double to, int n, int i) { return from + (to - from) * i / (n - 1); }

TEST(FeedForwardTable, AtItsNodesItIsTheDirectComputation) {
  const Estimate e;
  FeedForwardTable t;
  ASSERT_TRUE(t.build(e.view, grid()));
  EXPECT_EQ(t.failed_nodes(), 0);
  const FeedForwardGrid g = grid();
  for (int i : {0, 4, g.loads - 1}) {
    const double load = node_at(g.load_min_N, g.load_max_N, g.loads, i);
    MaxDrawbar best;
    ASSERT_TRUE(max_drawbar(e.view, load, g.slip_from, g.slip_to, 0.0, &best).ok());
    for (int j : {0, 7, g.slips - 1}) {
      const double slip = node_at(g.slip_from, g.slip_to, g.slips, j);
      Uncertain torque;
      ASSERT_TRUE(torque_for_slip(e.view, load, slip, 0.0, &torque).ok());
      const FeedForwardPoint p = t.at(load, slip);
      ASSERT_TRUE(p.valid);
      EXPECT_NEAR(p.optimal_slip.value, best.slip.value, 1e-9);
      EXPECT_NEAR(p.max_drawbar_N.value, best.drawbar_N.value, 1e-9);
      EXPECT_NEAR(p.max_drawbar_N.sigma, best.drawbar_N.sigma, 1e-9);
      EXPECT_NEAR(p.torque_Nm.value, torque.value, 1e-9);
      EXPECT_NEAR(p.torque_Nm.sigma, torque.sigma, 1e-9);
    }
  }
}

TEST(FeedForwardTable, BetweenNodesItErrsLessThanItsStatedTolerance) {
  const Estimate e;
  FeedForwardTable t;
  ASSERT_TRUE(t.build(e.view, grid()));
  const FeedForwardGrid g = grid();
  const double dl = (g.load_max_N - g.load_min_N) / (g.loads - 1), ds = (g.slip_to - g.slip_from) / (g.slips - 1);
  // The ranges the tolerances are relative to: the torque over the grid, and its sigma.
  Uncertain lo, hi;
  ASSERT_TRUE(torque_for_slip(e.view, g.load_min_N, g.slip_from, 0.0, &lo).ok());
  ASSERT_TRUE(torque_for_slip(e.view, g.load_max_N, g.slip_to, 0.0, &hi).ok());
  const double torque_range = std::abs(hi.value - lo.value), sigma_scale = std::max(hi.sigma, lo.sigma);
  double worst_value = 0.0, worst_sigma = 0.0;
  for (int i = 0; i + 1 < g.loads; i += 2) {
    for (int j = 0; j + 1 < g.slips; j += 3) {
      const double load = g.load_min_N + (i + 0.5) * dl, slip = g.slip_from + (j + 0.5) * ds;
      Uncertain torque;
      ASSERT_TRUE(torque_for_slip(e.view, load, slip, 0.0, &torque).ok());
      const FeedForwardPoint p = t.at(load, slip);
      ASSERT_TRUE(p.valid);
      worst_value = std::max(worst_value, std::abs(p.torque_Nm.value - torque.value) / torque_range);
      worst_sigma = std::max(worst_sigma, std::abs(p.torque_Nm.sigma - torque.sigma) / sigma_scale);
    }
  }
  EXPECT_LT(worst_value, kValueTolerance);
  EXPECT_LT(worst_sigma, kSigmaTolerance);
  RecordProperty("worst_torque_error_of_range", std::to_string(worst_value));
  RecordProperty("worst_torque_sigma_error", std::to_string(worst_sigma));
}

TEST(FeedForwardTable, NothingOutsideTheTableIsExtrapolated) {
  const Estimate e;
  FeedForwardTable t;
  EXPECT_FALSE(t.at(60.0, 0.2).valid) << "an empty table";
  ASSERT_TRUE(t.build(e.view, grid()));
  EXPECT_TRUE(t.at(60.0, 0.2).valid);
  EXPECT_FALSE(t.at(20.0, 0.2).valid);
  EXPECT_FALSE(t.at(200.0, 0.2).valid);
  EXPECT_FALSE(t.at(60.0, 0.95).valid);
  EXPECT_FALSE(t.at(60.0, -0.3).valid);
  EXPECT_FALSE(t.at(std::numeric_limits<double>::quiet_NaN(), 0.2).valid);
  EXPECT_FALSE(t.at(60.0, std::numeric_limits<double>::infinity()).valid);
  FeedForwardGrid bad = grid();
  bad.loads = FeedForwardTable::kMaxLoads + 1;
  EXPECT_FALSE(t.build(e.view, bad));
  EXPECT_FALSE(t.at(60.0, 0.2).valid);
}

}  // namespace
}  // namespace wtim::estimator
