// The drivetrain-loss fit of --calibrate-drivetrain.
#include <gtest/gtest.h>

#include "wtim/node/drivetrain_calibration.h"

namespace wtim::node {
namespace {

TEST(FrictionFit, RecoversCoulombAndViscousLossExactly) {
  constexpr double kTc = 0.05, kBv = 0.02, kTol = 1e-12;
  std::vector<FrictionPoint> points;
  for (double w : {-6.0, -3.0, -1.0, 1.0, 3.0, 6.0}) points.push_back({w, kTc * (w > 0 ? 1 : -1) + kBv * w});
  const FrictionFit f = fit_friction(points);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.coulomb_Nm, kTc, kTol);
  EXPECT_NEAR(f.viscous_Nm_s, kBv, kTol);
  EXPECT_NEAR(f.rms_Nm, 0.0, kTol);
  EXPECT_EQ(f.points, 6);
}

TEST(FrictionFit, SigmaGrowsWithTheScatter) {
  std::vector<FrictionPoint> quiet, noisy;
  const double wiggle[] = {0.001, -0.002, 0.0015, -0.001, 0.002, -0.0015};
  int i = 0;
  for (double w : {-6.0, -4.0, -2.0, 2.0, 4.0, 6.0}) {
    const double t = 0.05 * (w > 0 ? 1 : -1) + 0.02 * w;
    quiet.push_back({w, t + wiggle[i]});
    noisy.push_back({w, t + 10.0 * wiggle[i++]});
  }
  const FrictionFit a = fit_friction(quiet), b = fit_friction(noisy);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_NEAR(b.coulomb_sigma_Nm / a.coulomb_sigma_Nm, 10.0, 1e-9);
  EXPECT_NEAR(b.viscous_sigma_Nm_s / a.viscous_sigma_Nm_s, 10.0, 1e-9);
}

TEST(FrictionFit, OneSpeedCannotSeparateTheTwoLosses) {
  EXPECT_FALSE(fit_friction({{2.0, 0.09}, {2.0, 0.091}}).ok);
  EXPECT_FALSE(fit_friction({{2.0, 0.09}}).ok);
  EXPECT_FALSE(fit_friction({}).ok);
}

}  // namespace
}  // namespace wtim::node
