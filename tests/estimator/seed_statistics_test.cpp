// The estimator's claims about probabilities, checked over seeds (labelled
// slow: tens of fits each, left out of the sanitizer run): the joint fit's
// agreement test calls agreeing datasets disagreeing at about its stated
// rate, and a stated slip correlation makes sigma cover.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator_cases.h"
#include "wtim/estimator/joint_fit.h"

namespace wtim::estimator {
namespace {

using test::two_wheels;

// The agreement test's false alarms on datasets that do agree, over seeds:
// at alpha 1 %, 40 seeds have 3 or more false alarms with probability 0.8 %.
TEST(JointFit, TheAgreementTestRarelyCallsAgreeingDatasetsDisagreeing) {
  constexpr int kSeeds = 40, kMaxFalseAlarms = 2;
  int false_alarms = 0;
  double sum_p = 0.0;
  for (int seed = 100; seed < 100 + kSeeds; ++seed) {
    const JointFitResult r = fit_joint(two_wheels(static_cast<unsigned>(seed)));
    ASSERT_FALSE(r.failed) << "seed " << seed << ": " << r.failure;
    ASSERT_TRUE(r.agreement.tested);
    false_alarms += r.agreement.agree() ? 0 : 1;
    sum_p += r.agreement.p_value;
  }
  EXPECT_LE(false_alarms, kMaxFalseAlarms);
  // Under agreement p is uniform: its mean is 1/2 (sd 0.046 over 40).
  EXPECT_NEAR(sum_p / kSeeds, 0.5, 0.15);
}

/// RMS over seeds of (estimate - truth) / sigma, per parameter.
std::array<double, 3> rms_z(double tau_s, int seeds) {
  const ModelConfig truth = test::paper_config(test::accuracy_cases()[0].file);
  std::array<double, 3> sum{};
  for (int seed = 1; seed <= seeds; ++seed) {
    const FitResult r = fit_batch(test::correlated_cell(static_cast<unsigned>(seed), tau_s));
    EXPECT_FALSE(r.failed) << "seed " << seed << ": " << r.failure;
    for (int i = 0; i < 3; ++i) {
      const double z = (r.params[r.free.id(i)] - truth.params[r.free.id(i)]) / r.posterior.std_si[i];
      sum[static_cast<std::size_t>(i)] += z * z / seeds;
    }
  }
  for (double& s : sum) s = std::sqrt(s);
  return sum;
}

// The README's calibration cell FJS-1, slip sigma 0.02, rho 0.9.  Told the
// correlation time, RMS z is 1 (over 40 seeds its sd is 0.11); not told, the
// HAC sandwich alone leaves K's at 1.5-2.1 (the measurement).
TEST(SlipCorrelation, StatedItMakesSigmaCoverOverSeeds) {
  constexpr int kSeeds = 40;
  constexpr double kLow = 0.75, kHigh = 1.3;
  const double tau_s = -1.0 / std::log(0.9);
  const std::array<double, 3> stated = rms_z(tau_s, kSeeds), unstated = rms_z(0.0, kSeeds);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(stated[static_cast<std::size_t>(i)], kLow) << i;
    EXPECT_LT(stated[static_cast<std::size_t>(i)], kHigh) << i;
  }
  EXPECT_GT(unstated[2], kHigh) << "K: the stated correlation is what calibrates it";
}

}  // namespace
}  // namespace wtim::estimator
