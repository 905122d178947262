// Coverage of the input-noise fits over seeds (labelled slow: 20-60 fits per
// test, left out of the sanitizer run, whose input_noise_test.cpp checks the
// derivatives, the whitening and one errors-in-variables solve).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "accuracy_case.h"
#include "estimator_cases.h"
#include "online_stream.h"
#include "sweep_drive.h"
#include "synthetic_data.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/input_noise.h"
#include "wtim/estimator/online_estimator.h"
#include "wtim/estimator/prior.h"

namespace wtim::estimator {
namespace {

using test::paper_config;

// --- Coverage under slip noise -------------------------------------------

struct Coverage {
  double rms_z = 0.0;         ///< over seeds and over c, phi and K of (estimate - truth) / sigma
  double mean_chi2_per_dof = 0.0;
  int not_stated = 0;         ///< fits whose covariance does not rest on the stated noise
};

Coverage coverage(double slip_std, bool state, int seeds) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const FreeParameters free = FreeParameters::parse("c,phi,K");
  Coverage out;
  double sum = 0.0;
  int n = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const FitResult r =
        fit_batch(test::at_truth_input(truth, test::fjs1_slip_noise_spec(slip_std, state, static_cast<unsigned>(seed))));
    EXPECT_FALSE(r.failed) << r.failure;
    if (state) {
      EXPECT_EQ(r.samples_with_input_noise, r.samples_used);
    }
    out.mean_chi2_per_dof += r.chi2_per_dof / seeds;
    out.not_stated += r.covariance_kind != CovarianceKind::kStatedNoise ? 1 : 0;
    for (int i = 0; i < free.size(); ++i) {
      const double z = (r.params[free.id(i)] - truth.params[free.id(i)]) / r.posterior.std_si[i];
      sum += z * z;
      ++n;
    }
  }
  out.rms_z = std::sqrt(sum / n);
  return out;
}

// 30 seeds x 3 parameters: with independent z the RMS lies in [0.77, 1.21]
// with 99.9 % probability (chi-square, 90 dof).  The parameters of one seed
// are correlated (c and phi at -0.9), which widens it; the bounds below are
// that interval widened by half its half-width.
constexpr int kCoverageSeeds = 30;
constexpr double kRmsZLow = 0.66, kRmsZHigh = 1.32;
// The mean chi2/dof of 30 fits of 96 values: standard error sqrt(2/93/30) =
// 0.027, so +-0.09 is its 99.9 % interval.
constexpr double kMeanChi2Tolerance = 0.09;

// Measured over 100 seeds (slip noise 0.02): stated, RMS z 0.99 and mean
// chi2/dof 1.01; left out, chi2/dof 1.75, 69 of 100 fits inflated by it.
TEST(InputNoise, StatedSlipNoiseGivesSigmasThatCoverTheTruth) {
  const Coverage c = coverage(0.02, true, kCoverageSeeds);
  EXPECT_GT(c.rms_z, kRmsZLow);
  EXPECT_LT(c.rms_z, kRmsZHigh);
  EXPECT_NEAR(c.mean_chi2_per_dof, 1.0, kMeanChi2Tolerance);
}

TEST(InputNoise, UnstatedSlipNoiseShowsInChiSquareAndTheCovarianceSaysSo) {
  // The same data with the slip noise left out: the residuals are wider
  // than the stated output noise allows, and the report says that its
  // covariance was scaled by chi2/dof (or replaced by the sandwich) rather
  // than resting on the noise.
  const Coverage c = coverage(0.02, false, kCoverageSeeds);
  EXPECT_GT(c.mean_chi2_per_dof, 1.0 + 3.0 * kMeanChi2Tolerance);
  EXPECT_GT(c.not_stated, kCoverageSeeds / 2);
}

// The effective-variance whitening is the first-order, profile form of the
// exact errors-in-variables fit (latent slip and load per sample).  Measured
// over 30 seeds (slip noise 0.02, load noise 2 N): the two estimates differ
// by 0.25-0.37 sigma RMS (at most 0.56), their sigmas by at most 6 %, and
// both cover the truth alike (RMS z 0.77-0.93 and 0.78-0.89).  Two
// estimators of one dataset differ; the bound is on their RMS difference.
constexpr int kEivSeeds = 8;
constexpr double kEivRmsDifferenceSigmas = 0.5;
constexpr double kEivSigmaRatio = 0.1;

TEST(InputNoise, EffectiveVarianceAgreesWithTheErrorsInVariablesReference) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const FreeParameters free = FreeParameters::parse("c,phi,K");
  std::array<double, 3> sum_sq{};
  for (int seed = 1; seed <= kEivSeeds; ++seed) {
    test::SyntheticSpec spec = test::fjs1_slip_noise_spec(0.02, true, static_cast<unsigned>(seed));
    spec.load_noise_std_N = 2.0;
    const auto [ev, eiv] = test::fit_ev_and_eiv(test::at_truth_input(truth, spec));
    ASSERT_FALSE(ev.failed) << ev.failure;
    ASSERT_FALSE(eiv.failed) << eiv.failure;
    EXPECT_EQ(eiv.input_noise_method, InputNoiseMethod::kErrorsInVariables);
    for (int i = 0; i < free.size(); ++i) {
      const double s = eiv.posterior.std_si[i];
      const double d = (ev.params[free.id(i)] - eiv.params[free.id(i)]) / s;
      sum_sq[static_cast<std::size_t>(i)] += d * d;
      EXPECT_NEAR(ev.posterior.std_si[i] / s, 1.0, kEivSigmaRatio) << free.path(i) << " seed " << seed;
    }
  }
  for (int i = 0; i < free.size(); ++i) {
    EXPECT_LT(std::sqrt(sum_sq[static_cast<std::size_t>(i)] / kEivSeeds), kEivRmsDifferenceSigmas) << free.path(i);
  }
}

// --- Load noise -----------------------------------------------------------

// The README's calibration cell "sand, load sigma 3 %" (accuracy sweep, the
// generic start).  Before the load's sigma softened the equilibrium
// residual, the effective variance attenuated the load's effect like any
// regression on a noisy regressor: over 200 seeds the mean z of c was +0.72
// and of phi -0.74 (1 sigma coverage 55 and 50 %); now +0.14 and -0.16.
// Over 60 seeds the mean z of an unbiased fit has sd 0.13: 0.45 is 3.5 sd.
TEST(InputNoise, AStatedLoadNoiseLeavesTheSandFitUnbiasedOverSeeds) {
  constexpr int kSeeds = 60;
  constexpr double kMaxMeanZ = 0.45, kRmsLow = 0.75, kRmsHigh = 1.3;
  const test::AccuracyCase c = test::accuracy_cases()[1];
  const ModelConfig truth = paper_config(c.file);
  std::array<double, 3> sum{}, sum_sq{};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    test::SyntheticSpec spec = test::accuracy_spec(c, 500u + static_cast<unsigned>(seed));
    spec.load_noise_std_N = 0.03 * test::mean_load_N(c);
    spec.state_input_sigma = true;
    const FitResult r = fit_batch(test::accuracy_cell_input(c, truth, spec));
    ASSERT_FALSE(r.failed) << "seed " << seed << ": " << r.failure;
    for (int i = 0; i < 3; ++i) {
      const double z = (r.params[r.free.id(i)] - truth.params[r.free.id(i)]) / r.posterior.std_si[i];
      sum[static_cast<std::size_t>(i)] += z / kSeeds;
      sum_sq[static_cast<std::size_t>(i)] += z * z / kSeeds;
    }
  }
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_LT(std::abs(sum[k]), kMaxMeanZ) << i;
    EXPECT_GT(std::sqrt(sum_sq[k]), kRmsLow) << i;
    EXPECT_LT(std::sqrt(sum_sq[k]), kRmsHigh) << i;
  }
}

// Online, the same load noise on sand: the change detector compares each
// innovation, taken at the measured load's equilibrium, with the window's
// residuals, whose latent sinkage absorbs the load error.  Without the load
// profiled out of the innovation, 17-21 % of 60 s runs alarmed on an
// unchanged soil (and ended unconverged); with it, 0 of 40.  Over 20 runs at
// a rate of 0.2, P(at most 1 alarm) is 7 %.
TEST(InputNoise, AStatedLoadNoiseRaisesNoChangeAlarmOnline) {
  constexpr int kRuns = 20, kMaxAlarms = 1;
  constexpr double kRun_s = 60.0;
  const test::AccuracyCase c = test::accuracy_cases()[1];
  const ModelConfig truth = paper_config(c.file);
  std::uint64_t alarms = 0;
  for (int run = 0; run < kRuns; ++run) {
    test::DriveNoise noise;
    noise.load_std_fraction = 0.03;
    noise.state_input_sigma = true;
    test::SweepDrive d(c, noise, 900u + static_cast<unsigned>(run));
    d.set_truth(truth);
    const ModelConfig start = test::generic_start(truth, c.shear_param);
    const FreeParameters free = FreeParameters::parse(c.free);
    OnlineEstimator est;
    ASSERT_TRUE(est.init(start, free, weak_prior(free, start.params), NoiseConfig{}, test::iteration_bounded_settings()))
        << est.error();
    d.drive(&est, kRun_s);
    alarms += est.changes_detected();
  }
  EXPECT_LE(alarms, static_cast<std::uint64_t>(kMaxAlarms));
}

}  // namespace
}  // namespace wtim::estimator
