// Feed-forward values and their delta-method sigma against Monte Carlo.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Cholesky>

#include "feed_forward_estimate.h"
#include "wtim/estimator/feed_forward.h"

namespace wtim::estimator {
namespace {

using Fixture = test::Fjs1Estimate;

/// Sample std of drawbar pull and torque at (load, slip) over theta ~ N(theta, cov).
void monte_carlo(const Fixture& f, double load, double slip, double* dp_std, double* t_std) {
  constexpr int kDraws = 400;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::MatrixXd l = f.view.covariance_si.llt().matrixL();
  std::vector<double> dp, tq;
  for (int k = 0; k < kDraws; ++k) {
    const Eigen::Vector3d z(g(rng), g(rng), g(rng));
    const Eigen::Vector3d d = l * z;
    std::array<double, kMaxFreeParams> th = f.theta;
    for (int i = 0; i < 3; ++i) th[static_cast<std::size_t>(i)] += d[i];
    EquilibriumResult eq;
    ASSERT_TRUE(solve_equilibrium(f.model.with(th.data()), f.model.options, load, slip, 0.0, {}, &eq).ok());
    dp.push_back(eq.output.wrench.force_N.x());
    tq.push_back(eq.output.torque_Nm());
  }
  const auto sd = [](const std::vector<double>& v) {
    double m = 0.0, s = 0.0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  };
  *dp_std = sd(dp);
  *t_std = sd(tq);
}

TEST(FeedForward, DeltaMethodSigmaMatchesMonteCarlo) {
  const Fixture f;
  for (double slip : {0.1, 0.3, 0.6}) {
    TractionPoint pt;
    ASSERT_TRUE(traction_at(f.view, 65.0, slip, 0.0, &pt).ok());
    double dp_std = 0.0, t_std = 0.0;
    monte_carlo(f, 65.0, slip, &dp_std, &t_std);
    // 400 draws: the sample std itself is uncertain by ~3.5 %; the model is mildly nonlinear.
    EXPECT_NEAR(pt.drawbar_N.sigma, dp_std, 0.15 * dp_std) << "slip " << slip;
    EXPECT_NEAR(pt.torque_Nm.sigma, t_std, 0.15 * t_std) << "slip " << slip;
    EXPECT_FALSE(pt.drawbar_N.outside_data);
  }
}

TEST(FeedForward, ValuesEqualTheModelAtEquilibrium) {
  const Fixture f;
  Uncertain t;
  ASSERT_TRUE(torque_for_slip(f.view, 65.0, 0.25, 0.0, &t).ok());
  EquilibriumResult eq;
  ASSERT_TRUE(solve_equilibrium(f.model.with(f.theta.data()), f.model.options, 65.0, 0.25, 0.0, {}, &eq).ok());
  EXPECT_NEAR(t.value, eq.output.torque_Nm(), 1e-9 * std::abs(eq.output.torque_Nm()));
}

TEST(FeedForward, MaximumDrawbarPullIsAMaximumOfTheCurve) {
  const Fixture f;
  MaxDrawbar m;
  ASSERT_TRUE(max_drawbar(f.view, 65.0, 0.0, 0.9, 0.0, &m).ok());
  std::vector<TractionPoint> curve;
  ASSERT_TRUE(traction_curve(f.view, 65.0, 0.0, 0.9, 19, 0.0, &curve).ok());
  for (const TractionPoint& p : curve) EXPECT_LE(p.drawbar_N.value, m.drawbar_N.value + 1e-9) << p.slip;
  EXPECT_GT(m.drawbar_N.sigma, 0.0);
  if (!m.at_range_edge) {
    EXPECT_GT(m.slip.sigma, 0.0);
  }
  // 0.9 is beyond the data's 0.8: flagged.
  TractionPoint far;
  ASSERT_TRUE(traction_at(f.view, 65.0, 0.9, 0.0, &far).ok());
  EXPECT_TRUE(far.drawbar_N.outside_data);
  ASSERT_TRUE(traction_at(f.view, 120.0, 0.3, 0.0, &far).ok());
  EXPECT_TRUE(far.torque_Nm.outside_data);  // load beyond the data
}

}  // namespace
}  // namespace wtim::estimator
