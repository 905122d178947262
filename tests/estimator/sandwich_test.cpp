// The sandwich (HAC) covariance: with white scores it stays the model-based
// one (it switches in about 0.1 % of cases by its threshold); with AR(1)
// scores it finds the long-run variance the information matrix misses.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "wtim/estimator/sandwich.h"

namespace wtim::estimator {
namespace {

constexpr int kSamples = 200;

/// A one-parameter problem with unit information per sample: C = 1/n.
struct Scores {
  std::vector<double> s;
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Constant(1, 1, 1.0 / kSamples);
  Prior prior;
  Scores() {
    prior.mean_si = {0.0};
    prior.std_si = {1e6};  // adds nothing
  }
};

Scores ar1_scores(double rho, unsigned seed) {
  Scores out;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double x = gauss(rng);
  for (int t = 0; t < kSamples; ++t) {
    out.s.push_back(x);  // unit marginal variance
    x = rho * x + std::sqrt(1.0 - rho * rho) * gauss(rng);
  }
  return out;
}

TEST(Sandwich, WhiteScoresKeepTheModelBasedCovariance) {
  constexpr int kRuns = 1000;
  int used = 0;
  for (int r = 0; r < kRuns; ++r) {
    const Scores sc = ar1_scores(0.0, 100u + static_cast<unsigned>(r));
    const Sandwich h = sandwich_covariance(sc.covariance, sc.prior, sc.s.data(), kSamples, 1);
    used += h.used ? 1 : 0;
    if (!h.used) {
      EXPECT_EQ(h.covariance_si(0, 0), sc.covariance(0, 0));
    }
  }
  // Designed for 0.1 %; the bandwidth chosen from the same scores adds
  // some (measured: 5 of 1000): at most 1 %.
  EXPECT_LE(used, kRuns / 100);
}

TEST(Sandwich, Ar1ScoresGetTheirLongRunVariance) {
  // rho 0.9: the long-run variance is (1 + rho) / (1 - rho) = 19 times the
  // model's.  Bartlett with Andrews' bandwidth recovers a good part of it.
  int used = 0;
  double ratio_sum = 0.0;
  constexpr int kRuns = 50;
  for (int r = 0; r < kRuns; ++r) {
    const Scores sc = ar1_scores(0.9, 900u + static_cast<unsigned>(r));
    const Sandwich h = sandwich_covariance(sc.covariance, sc.prior, sc.s.data(), kSamples, 1);
    used += h.used ? 1 : 0;
    ratio_sum += h.largest_ratio;
    EXPECT_GT(h.bandwidth, 5);
  }
  EXPECT_EQ(used, kRuns);
  EXPECT_GT(ratio_sum / kRuns, 5.0);
  EXPECT_LT(ratio_sum / kRuns, 19.0 * 1.2);
}

TEST(Sandwich, TooFewSamplesAreNotUsed) {
  const Scores sc = ar1_scores(0.9, 1u);
  EXPECT_FALSE(sandwich_covariance(sc.covariance, sc.prior, sc.s.data(), 1, 1).used);
}

}  // namespace
}  // namespace wtim::estimator
