// A slip error shared by neighbouring samples, stated as a correlation time
// (slip_correlation.h): the meat is the direct sum over pairs of one wheel,
// a vanishing correlation time changes nothing, and over seeds the stated
// correlation makes sigma cover where the independent samples' does not.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "estimator_cases.h"
#include "online_stream.h"
#include "sweep_drive.h"
#include "wtim/estimator/online_estimator.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/slip_correlation.h"

namespace wtim::estimator {
namespace {

TEST(SlipCorrelation, TheMeatIsTheSumOverPairsOfOneWheel) {
  constexpr int kN = 40, kK = 3;
  constexpr double kTau_s = 3.0;
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  std::vector<FitSample> samples(kN);
  Eigen::Matrix<double, kN, kK, Eigen::RowMajor> b;
  for (int i = 0; i < kN; ++i) {
    samples[static_cast<std::size_t>(i)].wheel = i % 2;                  // two wheels, interleaved
    samples[static_cast<std::size_t>(i)].time_s = 0.5 * (kN - i) + 0.1 * g(rng);  // in reverse order
    for (int a = 0; a < kK; ++a) b(i, a) = g(rng);
  }
  Eigen::MatrixXd direct = Eigen::MatrixXd::Zero(kK, kK);
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      const FitSample &si = samples[static_cast<std::size_t>(i)], &sj = samples[static_cast<std::size_t>(j)];
      if (i == j || si.wheel != sj.wheel) continue;
      direct += std::exp(-std::abs(si.time_s - sj.time_s) / kTau_s) * b.row(i).transpose() * b.row(j);
    }
  }
  const Eigen::MatrixXd meat = correlated_slip_meat(samples.data(), kN, b.data(), kK, kTau_s);
  constexpr double kRounding = 1e-12;
  EXPECT_LT((meat - direct).norm(), kRounding * direct.norm());
  EXPECT_EQ(correlated_slip_meat(samples.data(), kN, b.data(), kK, 0.0).norm(), 0.0);
}

using test::correlated_cell;

TEST(SlipCorrelation, AVanishingCorrelationTimeLeavesTheCovariance) {
  BatchFitSettings no_hac;
  no_hac.sandwich = false;  // the stated correlation replaces it; compare like with like
  const FitResult white = fit_batch(correlated_cell(3, 0.0), no_hac);
  const FitResult tiny = fit_batch(correlated_cell(3, 1e-3), no_hac);  // rho = e^-1000 between samples
  ASSERT_FALSE(white.failed || tiny.failed);
  EXPECT_EQ(tiny.slip_correlation_time_s, 1e-3);
  EXPECT_NEAR(tiny.slip_correlation_ratio, 1.0, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(tiny.posterior.std_si[i] / white.posterior.std_si[i], 1.0, 1e-9);
}

/// The calibration bench's online drive (two wheels alternating, slip sigma
/// 0.02, rho 0.9 per wheel sample, output sigma stated x sigma_factor) for
/// until_s through `est`.
void drive_online(double tau_s, OnlineEstimator* est, double until_s = 30.0, double sigma_factor = 1.0) {
  const test::AccuracyCase c = test::accuracy_cases()[0];
  const ModelConfig truth = test::paper_config(c.file);
  test::DriveNoise noise;
  noise.slip_std = 0.02;
  noise.rho = 0.9;
  noise.state_input_sigma = true;
  noise.sigma_factor = sigma_factor;
  test::SweepDrive d(c, noise, 11);
  d.set_truth(truth);
  const ModelConfig start = test::generic_start(truth, c.shear_param);
  const FreeParameters free = FreeParameters::parse(c.free);
  NoiseConfig stated;
  stated.input.slip_correlation_time_s = tau_s;
  EXPECT_TRUE(est->init(start, free, weak_prior(free, start.params), stated, test::iteration_bounded_settings()));
  d.drive(est, until_s);
}

/// The last estimate of 30 s of that drive.
OnlineEstimate online_last(double tau_s) {
  OnlineEstimator est;
  drive_online(tau_s, &est);
  return est.estimate();
}

// Online, the same covariance replaces the HAC: wider than the independent
// samples' by about the batch fit's factor, and never narrower.
TEST(SlipCorrelation, OnlineTheStatedCorrelationWidensTheWindowsSigma) {
  const OnlineEstimate white = online_last(0.0), stated = online_last(test::SweepDrive::correlation_time_s(0.9));
  ASSERT_TRUE(white.valid && stated.valid);
  EXPECT_EQ(stated.covariance_kind, CovarianceKind::kStatedNoise);
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    // The weights are unchanged; only when to re-whiten follows the sigma.
    EXPECT_NEAR(stated.value_si[k], white.value_si[k], 0.1 * white.std_si[k]) << i;
  }
  EXPECT_GT(stated.std_si[2], 1.3 * white.std_si[2]) << "K";
}

// Under a stated correlation (no sandwich) residuals wider than the stated
// output sigma allow scale the covariance by chi2/dof, as in the batch fit:
// at sigma stated x 0.5 the reported sigma is not half the one at the true
// sigma, and says it rests on the residuals.
TEST(SlipCorrelation, OnlineResidualsWiderThanStatedScaleTheCorrelatedCovariance) {
  const double tau_s = test::SweepDrive::correlation_time_s(0.9);
  OnlineEstimator right, half;
  drive_online(tau_s, &right);
  drive_online(tau_s, &half, 30.0, 0.5);
  const OnlineEstimate& r = right.estimate();
  const OnlineEstimate& h = half.estimate();
  ASSERT_TRUE(r.valid && h.valid);
  EXPECT_EQ(r.covariance_kind, CovarianceKind::kStatedNoise);
  EXPECT_EQ(h.covariance_kind, CovarianceKind::kResidualScaled);
  // Unscaled, sigma would be between half the right one (all output noise)
  // and the right one (all slip error).  chi2/dof scales the slip error's
  // share too, which was stated right, so the result is conservative: at
  // least about the right sigma, at most sqrt(chi2/dof) times it.
  constexpr double kNotHalf = 0.8, kRelativeTolerance = 0.05;
  ASSERT_GT(h.chi2_per_dof, 1.0);
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_GT(h.std_si[k] / r.std_si[k], kNotHalf) << i;
    EXPECT_LT(h.std_si[k] / r.std_si[k], std::sqrt(h.chi2_per_dof) * (1.0 + kRelativeTolerance)) << i;
  }
}

// Under a stated correlation the score test does not split its noise into
// output and input parts (score_test.h): the window's scores hold a slow slip
// error only in part, so the input factor they measure is short.  The
// factors stay exactly one; with white slip errors they are measured.
TEST(SlipCorrelation, OnlineTheStatedCorrelationLeavesTheScoreTestsNoiseUnsplit) {
  OnlineEstimator white, stated;
  const double until_s = 120.0;  // the lagged reference is ready after about two window turnovers
  drive_online(0.0, &white, until_s);
  drive_online(test::SweepDrive::correlation_time_s(0.9), &stated, until_s);
  ASSERT_TRUE(white.change_detector().score_ready() && stated.change_detector().score_ready());
  const ScoreReference& s = stated.change_detector().score_reference();
  EXPECT_EQ(s.output_factor, 1.0);
  EXPECT_EQ(s.input_factor, 1.0);
  const ScoreReference& w = white.change_detector().score_reference();
  EXPECT_TRUE(w.output_factor != 1.0 || w.input_factor != 1.0) << "the white run's factors were not measured";
}

}  // namespace
}  // namespace wtim::estimator
