// Convergence of the whole pipeline to the plant's soil (label slow: tens of
// seconds of simulated driving).  See pipeline.h.
#include <algorithm>
#include <optional>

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

/// Same model, exact telemetry: only CAN's float32 and the solver's
/// tolerances stand between the last estimate and the plant's truth.
void expect_recovers_the_plant_soil(const Pipeline& p) {
  ASSERT_FALSE(p.out.estimates.empty());
  const soil_estimate_t& last = p.out.estimates.back();
  const Params<double>& truth = p.plant_config.truth.params;
  constexpr double kRelTol = 0.01;
  for (Param id : {Param::kCohesion, Param::kFrictionAngle, Param::kShearModulus}) {
    EXPECT_NEAR(estimated(last, id), truth[id], kRelTol * truth[id]) << param_info(id).path;
  }
  EXPECT_TRUE(last.quality_flags & soil_estimate_t::QUALITY_CONVERGED);
}

TEST(PipelineConvergence, NoiseFreeTelemetryRecoversThePlantSoil) {
  Pipeline p(test::sim_config(), /*noise=*/false);
  p.run(30.0);
  expect_recovers_the_plant_soil(p);
}

TEST(PipelineConvergence, AMirroredLeftSideAndMixedDrivetrainsRecoverThePlantSoil) {
  // The plant's left motors turn backwards and its rear wheels have other
  // gearboxes; the node is told so per wheel.  The same recovery as above.
  const std::string plant_path = testing::TempDir() + "/rover4_mirrored_mixed.toml";
  test::write_mirrored_mixed_plant(plant_path);
  Pipeline p(test::config_from_text(test::mirrored_mixed_node_text()), /*noise=*/false, plant_path);
  ASSERT_EQ(p.plant_config.wheels[0].direction, -1);
  ASSERT_DOUBLE_EQ(p.plant_config.wheels[3].drivetrain.gear_ratio, test::kRearGearRatio);
  p.run(30.0);
  expect_recovers_the_plant_soil(p);
  for (const wheel_state_t& w : p.out.wheel_states) EXPECT_GT(w.wheel_speed_rad_s, 0.0) << "every wheel drives forward";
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
  EXPECT_EQ(p.loop.estimator().changes_detected(), 0u) << "a change on one soil: a false alarm";
}

/// Issue 3's accuracy goal for c, phi and K of `truth`.
bool in_bounds(const soil_estimate_t& e, const Params<double>& truth) {
  return std::fabs(e.friction_angle_rad - truth[Param::kFrictionAngle]) <= 1.5 * kPi / 180.0 &&
         std::fabs(e.shear_modulus_m - truth[Param::kShearModulus]) <= 0.15 * truth[Param::kShearModulus] &&
         std::fabs(e.cohesion_Pa - truth[Param::kCohesion]) <= std::max(300.0, 0.3 * truth[Param::kCohesion]);
}

// HIL scenario 2 on the host, deterministic: the soil changes under the
// two-ballast rig (hil/scenarios/transition_plant.toml).  The change is
// found, the estimate re-converges on the new soil, and no estimate flagged
// converged is outside the bounds of both soils: no mix of the two is
// published as confident.
TEST(PipelineConvergence, ATerrainChangeIsFoundAndNoMixOfTwoSoilsIsCalledConverged) {
  constexpr double kDetectedWithin_s = 3.0, kReconvergedWithin_s = 15.0, kRun_s = 60.0;
  NodeConfig config = load_node_config(std::string(WTIM_SOURCE_DIR) + "/hil/scenarios/two_wheels_node.toml");
  Pipeline p(config, /*noise=*/true, std::string(WTIM_SOURCE_DIR) + "/hil/scenarios/transition_plant.toml");
  ASSERT_EQ(p.plant_config.schedule.size(), 2u);
  const double switch_s = p.plant_config.schedule[1].start_s;
  const Params<double>& a = p.plant_config.schedule[0].model.params;
  const Params<double>& b = p.plant_config.schedule[1].model.params;
  std::optional<double> found_s;
  for (double t = 0.0; t < kRun_s; t += 0.5) {
    p.run(0.5);
    if (!found_s && p.loop.estimator().changes_detected() > 0) found_s = t + 0.5;
  }
  ASSERT_TRUE(found_s) << "the change was never detected";
  EXPECT_GT(*found_s, switch_s) << "a change detected on the first soil";
  EXPECT_LE(*found_s, switch_s + kDetectedWithin_s);
  std::optional<double> on_b_s;
  int converged_outside_both = 0;
  for (const soil_estimate_t& e : p.out.estimates) {
    const double t = utime_to_s(e.estimate_utime) - test::kStart_s;
    const bool converged = (e.quality_flags & soil_estimate_t::QUALITY_CONVERGED) != 0;
    if (converged && !in_bounds(e, a) && !in_bounds(e, b)) {
      ++converged_outside_both;
      ADD_FAILURE() << "converged at " << t << " s: c " << e.cohesion_Pa << " Pa, phi " << e.friction_angle_rad / kDegToRad
                    << " deg, K " << e.shear_modulus_m * 1e3 << " mm";
    }
    if (t <= switch_s) continue;
    if (!in_bounds(e, b)) {
      on_b_s.reset();
    } else if (!on_b_s) {
      on_b_s = t;
    }
  }
  EXPECT_EQ(converged_outside_both, 0);
  // The restart at the change is a reset for subscribers, as a commanded one.
  const bool reset_after = std::any_of(p.out.estimates.begin(), p.out.estimates.end(), [&](const soil_estimate_t& e) {
    return utime_to_s(e.estimate_utime) - test::kStart_s > switch_s && (e.quality_flags & soil_estimate_t::QUALITY_RESET);
  });
  EXPECT_TRUE(reset_after) << "no estimate after the detected change says QUALITY_RESET";
  ASSERT_TRUE(on_b_s) << "not on the new soil at the end";
  EXPECT_LE(*on_b_s, switch_s + kReconvergedWithin_s);
}

}  // namespace
}  // namespace wtim::node
