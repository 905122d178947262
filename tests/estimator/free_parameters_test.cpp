// --free parsing, short forms and bounds.
#include <gtest/gtest.h>

#include "wtim/estimator/free_parameters.h"

namespace wtim::estimator {
namespace {

TEST(FreeParameters, ShortFormsAndDottedPaths) {
  const FreeParameters f = FreeParameters::parse(kDefaultFreeList);
  ASSERT_EQ(f.size(), 3);
  EXPECT_EQ(f.id(0), Param::kCohesion);
  EXPECT_EQ(f.id(1), Param::kFrictionAngle);
  EXPECT_EQ(f.id(2), Param::kShearModulus);
  const FreeParameters g = FreeParameters::parse(" soil.cohesion , model.theta_m.0,K_w");
  EXPECT_EQ(g.id(1), Param::kThetaMA0);
  EXPECT_EQ(g.id(2), Param::kPeakShearDisplacement);
  const FreeParameters h = FreeParameters::parse("k_c,k_phi,n");  // the plates' parameters
  EXPECT_EQ(h.ids(), (std::vector<Param>{Param::kKc, Param::kKphi, Param::kSinkageExponent}));
}

TEST(FreeParameters, RejectsUnknownRepeatedAndTooMany) {
  EXPECT_THROW(FreeParameters::parse("c,soil.cohesoin"), std::invalid_argument);
  EXPECT_THROW(FreeParameters::parse("c,soil.cohesion"), std::invalid_argument);
  EXPECT_THROW(FreeParameters::parse(""), std::invalid_argument);
  EXPECT_THROW(FreeParameters::parse("c,,phi"), std::invalid_argument) << "an empty item is skipped silently";
  EXPECT_THROW(FreeParameters::parse("c,phi,"), std::invalid_argument);
  EXPECT_THROW(FreeParameters::parse("c,phi,K,soil.k_c,soil.k_phi,soil.sinkage_exponent,soil.unit_weight"),
               std::invalid_argument);
}

TEST(FreeParameters, EveryParameterHasAnOrderedBound) {
  for (const ParamInfo& info : kParamInfo) {
    const Bounds b = physical_bounds(info.id);
    EXPECT_LT(b.lower, b.upper) << info.path;
  }
}

}  // namespace
}  // namespace wtim::estimator
