// The Jacobian memo of the online window (jacobian_memo.h): a memoised cost
// answers exactly what its inner cost would, and a memoised window solve is
// bit-identical to a plain one, across consecutive solves as an online
// update runs them.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "synthetic_data.h"
#include "wtim/estimator/jacobian_memo.h"
#include "wtim/estimator/residual_stats.h"
#include "wtim/estimator/window_solver.h"

namespace wtim::estimator {
namespace {

constexpr int kFree = 3;

struct Evaluation {
  std::array<double, kSampleResiduals> residual{};
  std::array<double, kSampleResiduals * kFree> jacobian_theta{};
  std::array<double, kSampleResiduals> jacobian_sinkage{};
};

Evaluation evaluate(const ceres::CostFunction& cost, const std::array<double, kFree>& theta, double sinkage_m,
                    bool with_jacobians) {
  Evaluation e;
  const double* blocks[2] = {theta.data(), &sinkage_m};
  double* jacobians[2] = {e.jacobian_theta.data(), e.jacobian_sinkage.data()};
  EXPECT_TRUE(cost.Evaluate(blocks, e.residual.data(), with_jacobians ? jacobians : nullptr));
  return e;
}

void expect_identical(const Evaluation& a, const Evaluation& b) {
  EXPECT_EQ(a.residual, b.residual);
  EXPECT_EQ(a.jacobian_theta, b.jacobian_theta);
  EXPECT_EQ(a.jacobian_sinkage, b.jacobian_sinkage);
}

struct Fjs1Window {
  FitModel model;
  Prior prior;
  std::vector<FitSample> samples;
  std::array<double, kMaxFreeParams> theta{};
};

Fjs1Window fjs1_window() {
  const ModelConfig truth = test::paper_config("table4_fjs1_wheel_a.toml");
  test::SyntheticSpec spec;
  spec.loads_N = {50.0, 65.0, 80.0};
  spec.slips = test::slip_range(0.05, 0.8, 0.05);
  Fjs1Window w;
  w.model = FitModel{truth.params, truth.options, FreeParameters::parse("c,phi,K"), {}};
  w.prior = weak_prior(w.model.free, truth.params);
  w.samples = test::synthetic_run(truth, spec).samples;
  w.theta = {1200.0, 33.0 * kDegToRad, 0.015};  // away from the truth: the solves move
  return w;
}

TEST(JacobianMemo, AnswersBitForBitWhatItsInnerCostWould) {
  const Fjs1Window w = fjs1_window();
  const FitSample& s = w.samples[7];
  std::unique_ptr<ceres::CostFunction> plain(make_window_cost(w.model, s, nullptr));
  JacobianMemo memo;
  std::unique_ptr<ceres::CostFunction> memoised(make_window_cost(w.model, s, &memo));
  const std::array<double, kFree> theta = {w.theta[0], w.theta[1], w.theta[2]};
  const double h = 0.01;

  expect_identical(evaluate(*memoised, theta, h, true), evaluate(*plain, theta, h, true));  // a miss
  EXPECT_TRUE(memo.valid);
  expect_identical(evaluate(*memoised, theta, h, true), evaluate(*plain, theta, h, true));  // a hit

  // Residual-only evaluations elsewhere (Ceres' candidate steps) leave the memo alone.
  const std::array<double, kFree> moved = {theta[0] + 1.0, theta[1], theta[2]};
  EXPECT_EQ(evaluate(*memoised, moved, h, false).residual, evaluate(*plain, moved, h, false).residual);
  EXPECT_EQ(memo.theta[0], theta[0]);

  // Another point, or another noise sigma of the same sample, is a miss.
  expect_identical(evaluate(*memoised, moved, h, true), evaluate(*plain, moved, h, true));
  EXPECT_EQ(memo.theta[0], moved[0]);
  FitSample noisier = s;
  noisier.sigma[static_cast<std::size_t>(Channel::kTorque)] *= 2.0;
  std::unique_ptr<ceres::CostFunction> plain_noisier(make_window_cost(w.model, noisier, nullptr));
  std::unique_ptr<ceres::CostFunction> memoised_noisier(make_window_cost(w.model, noisier, &memo));
  expect_identical(evaluate(*memoised_noisier, moved, h, true), evaluate(*plain_noisier, moved, h, true));
}

/// Two consecutive solves, as two online updates: the second starts where the
/// first ended, after a few samples changed.
struct TwoSolves {
  std::array<double, kMaxFreeParams> theta{};
  std::vector<double> sinkage_m;
  Eigen::MatrixXd information;
  ResidualTable residuals;
  SolveOutcome second;
};

TwoSolves two_solves(const Fjs1Window& w, std::vector<JacobianMemo>* memo) {
  const int n = static_cast<int>(w.samples.size());
  std::vector<JacobianMemo*> memo_of;
  for (JacobianMemo& m : *memo) memo_of.push_back(&m);
  JacobianMemo* const* use = memo->empty() ? nullptr : memo_of.data();
  TwoSolves r;
  r.theta = w.theta;
  r.sinkage_m.assign(w.samples.size(), 0.0);
  std::vector<FitSample> samples = w.samples;
  initialise_sinkages(w.model, r.theta.data(), samples.data(), n, r.sinkage_m.data());
  const SolverBudget budget{2, 1e6, 1e-6};
  solve_window(w.model, w.prior, budget, samples.data(), n, r.theta.data(), r.sinkage_m.data(), use);
  for (int i = 0; i < 5; ++i) {  // new measurements in five slots
    samples[static_cast<std::size_t>(i)].value[static_cast<std::size_t>(Channel::kTorque)] *= 1.02;
    if (!memo->empty()) (*memo)[static_cast<std::size_t>(i)].invalidate();
  }
  r.second = solve_window(w.model, w.prior, budget, samples.data(), n, r.theta.data(), r.sinkage_m.data(), use);
  int failed = 0;
  r.information =
      marginal_information(w.model, samples.data(), n, r.theta.data(), r.sinkage_m.data(), &failed, use);
  r.residuals = residual_table(w.model, r.theta.data(), samples.data(), n, r.sinkage_m.data(), use);
  return r;
}

TEST(JacobianMemo, AMemoisedWindowSolveIsBitIdenticalToAPlainOne) {
  const Fjs1Window w = fjs1_window();
  std::vector<JacobianMemo> none;
  std::vector<JacobianMemo> memo(w.samples.size());
  const TwoSolves plain = two_solves(w, &none);
  const TwoSolves memoised = two_solves(w, &memo);
  EXPECT_GE(plain.second.iterations, 1);
  EXPECT_EQ(plain.theta, memoised.theta);
  EXPECT_EQ(plain.sinkage_m, memoised.sinkage_m);
  EXPECT_EQ(plain.information, memoised.information);
  EXPECT_EQ(plain.second.final_cost, memoised.second.final_cost);
  // Residuals recovered from the memo (the Huber form inverted) equal a model evaluation's.
  constexpr double kRoundoffRel = 1e-12;
  EXPECT_EQ(plain.residuals.measurements, memoised.residuals.measurements);
  EXPECT_NEAR(memoised.residuals.chi2, plain.residuals.chi2, kRoundoffRel * plain.residuals.chi2);
  EXPECT_NEAR(memoised.residuals.max_equilibrium_error_N, plain.residuals.max_equilibrium_error_N, 1e-12);
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    ASSERT_EQ(memoised.residuals.raw[k].size(), plain.residuals.raw[k].size());
    for (std::size_t i = 0; i < plain.residuals.raw[k].size(); ++i) {
      EXPECT_NEAR(memoised.residuals.normalised[k][i], plain.residuals.normalised[k][i], kRoundoffRel * 100.0);
    }
  }
}

TEST(JacobianMemo, HuberInverseUndoesTheRobustResidual) {
  constexpr double kThreshold = 3.0;
  for (double r : {-40.0, -3.5, -3.0, -0.2, 0.0, 1.0, 2.999, 3.0001, 12.0, 1e4}) {
    EXPECT_NEAR(huber_inverse(huber_residual(r, kThreshold), kThreshold), r, 1e-12 * std::max(1.0, std::abs(r)));
  }
  EXPECT_EQ(huber_inverse(7.0, 0.0), 7.0);  // robust loss off
}

}  // namespace
}  // namespace wtim::estimator
