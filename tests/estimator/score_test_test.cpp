// The change detector's score test (score_test.h) on the linear model of
// linear_score_drive.h: the cases a unit test can settle.  The seed sweeps
// (rates over hours, power over seeds) are score_test_statistics_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "linear_score_drive.h"

namespace wtim::estimator {
namespace {

using namespace test_score;

TEST(ScoreTest, AParameterStepIsFoundByTheScoreTestAfterItsOnset) {
  constexpr long kStepAt = 3000;
  Plant p(201);
  p.step << 0.0, 0.0, 1.0;
  p.step_from = kStepAt;
  const DriveRun run = drive(&p, kStepAt + 100, ChangeSettings{}, true);
  ASSERT_GE(run.first_alarm, kStepAt) << "no alarm, or one before the step";
  EXPECT_EQ(run.score_alarms, 1) << "the exceedance count alone misses this step";
  EXPECT_GE(run.first_onset + 10, static_cast<std::uint64_t>(kStepAt));
  EXPECT_LE(run.first_onset, static_cast<std::uint64_t>(run.first_alarm));
}

TEST(ScoreTest, NoScoresLeaveTheScoreTestOff) {
  ChangeDetector d;
  std::string error;
  ChangeSettings settings;
  settings.reference_lag = 0;
  ASSERT_TRUE(d.allocate(settings, kWindow, &error));
  std::vector<NormalisedResidual> r(100);
  for (auto& x : r) x.present = 0b1;
  d.set_reference(r.data(), 100, kK, kDt_s);
  EXPECT_TRUE(d.ready());
  EXPECT_FALSE(d.score_ready());
  std::vector<double> zeros(100 * kK, 0.0);
  const Eigen::Matrix3d h = Eigen::Matrix3d::Identity();
  const Theta theta = Theta::Zero();
  d.set_reference_scores(ScoreWindow{zeros.data(), 100, kK, h.data(), h.data(), theta.data()});
  EXPECT_FALSE(d.score_ready()) << "all-zero scores are failed samples, not a reference";
}

/// A reference window of `n` samples of the linear model with input noise,
/// its output noise at `output_sigma` stated sigmas.
ReferenceWindow window_with_input_noise(double output_sigma, int n, unsigned seed) {
  Plant p(seed);
  p.sigma = output_sigma;
  p.input_noise = true;
  std::deque<Whitened> window;
  for (int i = 0; i < n; ++i) window.push_back(whiten(p.next()));
  return ReferenceWindow(window);
}

/// E min(x^2, c^2) for x ~ N(0, sigma^2): the variance of a residual of
/// scale sigma after the Huber clip at c (in stated sigmas).
double clipped_variance(double sigma, double c) {
  const double a = c / sigma;
  const double inside = std::erf(a / std::sqrt(2.0));
  const double density = std::exp(-0.5 * a * a) / std::sqrt(2.0 * M_PI);
  return sigma * sigma * (inside - 2.0 * a * density) + c * c * (1.0 - inside);
}

TEST(ScoreTest, TheReferenceMeasuresTheOutputAndInputNoiseFactorsApart) {
  // kappa is the output's misstatement squared, lambda the input's (1: stated
  // right), both as the Huber clip leaves them: the new samples' scores are
  // clipped the same way (at sigma x 2, 13 % of the output-dominated
  // residuals are).  Over 20 sweeps the regression's error is a few percent.
  constexpr double kRelativeTolerance = 0.15;
  for (double output_sigma : {0.5, 1.0, 2.0}) {
    const ReferenceWindow w = window_with_input_noise(output_sigma, 4000, 5);
    const ScoreReference r = measure_score_reference(w.view(true), ScoreHistory{}, 1e-6);
    ASSERT_TRUE(r.ready);
    const double kappa = clipped_variance(output_sigma, kHuber);
    EXPECT_NEAR(r.output_factor, kappa, kRelativeTolerance * kappa) << "output sigma x " << output_sigma;
    EXPECT_NEAR(r.input_factor, 1.0, kRelativeTolerance) << "output sigma x " << output_sigma;
  }
}

TEST(ScoreTest, WithoutInputNoiseOrItsSplitBothFactorsAreOne) {
  Plant p(6);
  p.sigma = 2.0;
  std::deque<Whitened> window;
  for (int i = 0; i < 400; ++i) window.push_back(whiten(p.next()));
  const ScoreReference plain = measure_score_reference(ReferenceWindow(window).view(true), ScoreHistory{}, 1e-6);
  ASSERT_TRUE(plain.ready);
  EXPECT_EQ(plain.output_factor, 1.0) << "every sample is all output: M holds the misstatement";
  EXPECT_EQ(plain.input_factor, 1.0);
  const ScoreReference unsplit = measure_score_reference(window_with_input_noise(0.5, 400, 7).view(false), ScoreHistory{}, 1e-6);
  ASSERT_TRUE(unsplit.ready);
  EXPECT_EQ(unsplit.output_factor, 1.0);
  EXPECT_EQ(unsplit.input_factor, 1.0);
}

}  // namespace
}  // namespace wtim::estimator
