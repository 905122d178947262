// soil_estimate_t version 2: what the covariance rests on, and which wheel
// disagrees, travel with the estimate.
#include <gtest/gtest.h>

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
}

}  // namespace
}  // namespace wtim::node
