// HIL scenario 1 (issue 5): convergence.  wtim-node reads two ODrive wheels
// (two ballasts) on vcan0 that wtim-plant drives on FJS-1 through a slip sweep (0.05 ->
// 0.6 -> 0.05 in 20 s), with sensor noise and two effects only the truth
// carries unless the node's config models them.  Pass criterion, in bus
// time (seconds since the first frame on vcan0):
//   the soil estimate is inside issue 3's bounds (phi +- 1.5 deg, K +- 15 %,
//   c within max(0.3 kPa, 30 %)) by kConvergedBy_s, and every estimate
//   published after that stays inside them (at least kMinEstimatesAfter).
// Also: every frame the plant sent reached the node and is accounted for,
// and the node's CAN reader thread made no heap allocation (scenario 5).
// The run's logs (LCM, candump, truth) and report stay in the artefacts.
#include <gtest/gtest.h>

#include <algorithm>

#include "support/hil_env.hpp"
#include "support/rig_headroom.hpp"
#include "support/scenario.hpp"
#include "support/scenario_checks.hpp"
#include "support/scenario_log.hpp"
#include "support/scenario_report.hpp"
#include "wtim/plant/plant_config.h"

namespace wtim::hil {
namespace {

constexpr double kRunSeconds = 40.0;       ///< [s] two sweep periods
constexpr double kConvergedBy_s = 20.0;    ///< [s] bus time: one sweep (measured: 2-3 s)
constexpr std::size_t kMinEstimatesAfter = 3;

TEST(HilScenario, ConvergenceTwoBallastsFjs1) {
  WTIM_HIL_REQUIRE_VCAN0();
  const std::string source = WTIM_SOURCE_DIR;
  ScenarioSpec spec;
  spec.name = "convergence";
  spec.node_config = source + "/hil/scenarios/two_wheels_node.toml";
  spec.plant_config = source + "/hil/scenarios/convergence_plant.toml";
  spec.duration_s = kRunSeconds;
  const plant::PlantConfig plant = plant::load_plant_config(spec.plant_config.string());
  const SoilTruth truth = soil_truth(plant.truth.params);

  ScenarioRun run;
  ScenarioLog log;
  ASSERT_NO_FATAL_FAILURE(run_and_read(spec, &run, &log));

  ScenarioReport report;
  report.scenario = spec.name;
  report.description = "wtim-node against wtim-plant on vcan0: two wheels (50 N and 79.36 N) on FJS-1, slip swept 0.05-0.6 in 20 s, " +
                       fixed(kRunSeconds, 0) + " s.";
  const std::optional<double> entered = entered_for_good(log, truth);
  const std::size_t after = static_cast<std::size_t>(std::count_if(
      log.estimates.begin(), log.estimates.end(),
      [&](const soil_estimate_t& e) { return log.bus_time_s(e.estimate_utime) > kConvergedBy_s; }));
  const bool converged = entered && *entered <= kConvergedBy_s;
  report.add("inside issue 3's bounds, and stays", "by " + fixed(kConvergedBy_s, 0) + " s bus time",
             entered ? "from " + fixed(*entered, 1) + " s" : "not inside at the end", converged);
  report.add("estimates after that time", ">= " + std::to_string(kMinEstimatesAfter), std::to_string(after),
             after >= kMinEstimatesAfter);

  const soil_estimate_t& last = log.estimates.back();
  report.figures["last_c_Pa (value, sigma, truth)"] = {last.cohesion_Pa, last.cohesion_sigma_Pa, truth.c_Pa};
  report.figures["last_phi_deg (value, sigma, truth)"] = {last.friction_angle_rad / kDegToRad, last.friction_angle_sigma_rad / kDegToRad,
                                    truth.phi_rad / kDegToRad};
  report.figures["last_K_mm (value, sigma, truth)"] = {last.shear_modulus_m * 1e3, last.shear_modulus_sigma_m * 1e3, truth.K_m * 1e3};
  finish_scenario(report, run, log);
}

}  // namespace
}  // namespace wtim::hil
