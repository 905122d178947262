// soil_estimate_t version 2: what the covariance rests on, and which wheel
// disagrees, travel with the estimate.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "wtim/estimator/free_parameters.h"
#include "wtim/node/estimation_loop.h"
#include "wtim/node/messages.h"

namespace wtim::node {
namespace {

TEST(SoilEstimateMessage, CovarianceKindsAreTheEstimatorsInOrder) {
  EXPECT_EQ(+soil_estimate_t::COVARIANCE_STATED_NOISE, static_cast<int>(estimator::CovarianceKind::kStatedNoise));
  EXPECT_EQ(+soil_estimate_t::COVARIANCE_RESIDUAL_SCALED, static_cast<int>(estimator::CovarianceKind::kResidualScaled));
  EXPECT_EQ(+soil_estimate_t::COVARIANCE_SANDWICH, static_cast<int>(estimator::CovarianceKind::kSandwich));
}

TEST(SoilEstimateMessage, CarriesTheCovarianceKindAndTheDisagreeingWheels) {
  estimator::OnlineEstimate e;
  e.size = 3;
  e.covariance_kind = estimator::CovarianceKind::kSandwich;
  const estimator::FreeParameters free = estimator::FreeParameters::parse("c,phi,K");
  EstimateContext c;
  c.estimate = &e;
  c.free = &free;
  c.disagreeing_wheels = 0b0100;
  const soil_estimate_t m = make_soil_estimate(c, 1, 2.0);
  EXPECT_EQ(m.covariance_kind, +soil_estimate_t::COVARIANCE_SANDWICH);
  EXPECT_EQ(m.disagreeing_wheels, 0b0100);
}

TEST(ResidualTracker, NamesTheWheelThatStandsOut) {
  ResidualTracker t;
  for (int i = 0; i < 200; ++i) {
    for (std::size_t w = 0; w < 4; ++w) t.add(w, (w == 2 ? 0.5 : 0.0) + 0.01 * ((i + static_cast<int>(w)) % 3 - 1));
  }
  EXPECT_EQ(t.disagreeing_wheels(4), 0b0100);
  EXPECT_TRUE(t.wheel_disagrees(4));
  ResidualTracker agree;
  for (int i = 0; i < 200; ++i) {
    for (std::size_t w = 0; w < 4; ++w) agree.add(w, 0.01 * ((i + static_cast<int>(w)) % 3 - 1));
  }
  EXPECT_EQ(agree.disagreeing_wheels(4), 0);
  ResidualTracker pair;  // two wheels cannot say which of them is off
  for (int i = 0; i < 200; ++i) {
    for (std::size_t w = 0; w < 2; ++w) pair.add(w, (w == 1 ? 0.5 : 0.0) + 0.01 * ((i + static_cast<int>(w)) % 3 - 1));
  }
  EXPECT_EQ(pair.disagreeing_wheels(2), 0b11);
}

// The gate's error rate, measured: white Gaussian residuals whose scatter
// differs between wheels, as a rear-heavy rover's do, tested as the node
// tests them (after every tenth sample).  Stated: 6e-5 per wheel and test.
TEST(ResidualTracker, FalseAlarmRateOnAgreeingWheelsWithUnequalNoise) {
  constexpr std::array<double, 4> kSigma_Nm = {0.01, 0.01, 0.02, 0.02};
  constexpr int kSamplesPerWheel = 100000;
  constexpr int kTestEvery = 10;
  constexpr double kMaxFlaggedFraction = 1e-3;  ///< 4 wheels x 6e-5, with room for the tests' overlap
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  ResidualTracker t;
  int tests = 0, flagged = 0;
  for (int i = 0; i < kSamplesPerWheel; ++i) {
    for (std::size_t w = 0; w < kSigma_Nm.size(); ++w) t.add(w, kSigma_Nm[w] * unit(rng));
    if (i % kTestEvery != 0) continue;
    ++tests;
    flagged += t.disagreeing_wheels(kSigma_Nm.size()) != 0 ? 1 : 0;
  }
  EXPECT_LT(static_cast<double>(flagged) / tests, kMaxFlaggedFraction) << flagged << " of " << tests;
}

// The same, with residuals correlated from one block mean to the next, as
// a misfit that follows the slip sweep makes them (AR(1), rho 0.9): the white
// variance of a running mean is about (1 + rho) / (1 - rho) = 19 times too
// small, and the gate flagged a wheel on 73 % of the tests (seed 11).
TEST(ResidualTracker, FalseAlarmRateOnAgreeingWheelsWithCorrelatedResiduals) {
  constexpr std::array<double, 4> kSigma_Nm = {0.01, 0.01, 0.02, 0.02};
  constexpr double kRho = 0.9;
  constexpr int kSeeds = 5;  // one seed's count is a handful: pooled, the rate is measured
  constexpr int kSamplesPerWheel = 100000;
  constexpr int kTestEvery = 10;
  constexpr double kMaxFlaggedFraction = 1e-3;  ///< as for white residuals (measured 5e-4)
  int tests = 0, flagged = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    std::mt19937 rng(11 + seed);
    std::normal_distribution<double> unit(0.0, 1.0);
    ResidualTracker t;
    std::array<double, 4> state{};
    for (int i = 0; i < kSamplesPerWheel; ++i) {
      for (std::size_t w = 0; w < kSigma_Nm.size(); ++w) {
        state[w] = kRho * state[w] + std::sqrt(1.0 - kRho * kRho) * kSigma_Nm[w] * unit(rng);
        t.add(w, state[w]);
      }
      if (i % kTestEvery != 0) continue;
      ++tests;
      flagged += t.disagreeing_wheels(kSigma_Nm.size()) != 0 ? 1 : 0;
    }
  }
  std::printf("flagged on %d of %d tests\n", flagged, tests);
  EXPECT_LT(static_cast<double>(flagged) / tests, kMaxFlaggedFraction) << flagged << " of " << tests;
}

}  // namespace
}  // namespace wtim::node
