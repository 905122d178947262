// Convergence of the whole pipeline to the plant's soil (label slow: tens of
// seconds of simulated driving).  See pipeline.h.
#include "pipeline.h"

namespace wtim::node {
namespace {

using test::Pipeline;

double estimated(const soil_estimate_t& e, Param p) {
  switch (p) {
    case Param::kCohesion: return e.cohesion_Pa;
    case Param::kFrictionAngle: return e.friction_angle_rad;
    default: return e.shear_modulus_m;
  }
}

TEST(PipelineConvergence, NoiseFreeTelemetryRecoversThePlantSoil) {
  Pipeline p(test::sim_config(), /*noise=*/false);
  p.run(30.0);
  ASSERT_FALSE(p.out.estimates.empty());
  const soil_estimate_t& last = p.out.estimates.back();
  const Params<double>& truth = p.plant_config.truth.params;
  // Same model, exact telemetry: only CAN's float32 and the solver's
  // tolerances stand between the estimate and the truth.
  constexpr double kRelTol = 0.01;
  for (Param id : {Param::kCohesion, Param::kFrictionAngle, Param::kShearModulus}) {
    EXPECT_NEAR(estimated(last, id), truth[id], kRelTol * truth[id]) << param_info(id).path;
  }
  EXPECT_TRUE(last.quality_flags & soil_estimate_t::QUALITY_CONVERGED);
}

TEST(PipelineConvergence, NoisyTelemetryLandsInsideTheEstimatorIssueBounds) {
  Pipeline p(test::sim_config(), /*noise=*/true);
  p.run(40.0);
  ASSERT_FALSE(p.out.estimates.empty());
  const soil_estimate_t& last = p.out.estimates.back();
  const Params<double>& truth = p.plant_config.truth.params;
  // Issue 3's accuracy goal: phi within 1.5 deg, K within 15 %, c within
  // the larger of 0.3 kPa and 30 %.
  EXPECT_NEAR(last.friction_angle_rad, truth[Param::kFrictionAngle], 1.5 * kPi / 180.0);
  EXPECT_NEAR(last.shear_modulus_m, truth[Param::kShearModulus], 0.15 * truth[Param::kShearModulus]);
  EXPECT_NEAR(last.cohesion_Pa, truth[Param::kCohesion], std::max(300.0, 0.3 * truth[Param::kCohesion]));
  EXPECT_EQ(last.terrain_class_id, 2) << "the data/soils.toml number of class fjs1";
}

}  // namespace
}  // namespace wtim::node
