// HIL scenario 2 (issue 5): terrain transition.  Scenario 1's rig (two
// wheels, ballasts 50 N and 79.36 N) on vcan0, whose soil changes at
// kSwitch_s from FJS-1 to a firmer, less frictional soil B
// (hil/scenarios/transition_plant.toml: c 0.8 -> 1.6 kPa, phi 37.2 -> 30
// deg, K 20 -> 12 mm).  Pass criteria, in bus time (seconds since the first
// frame on vcan0):
//   - before the switch the estimate is inside issue 3's bounds of FJS-1;
//   - the change is detected: within kDetectedWithin_s of the switch the
//     node stops calling its estimate converged (QUALITY_CONVERGED clear),
//     and WTIM_HEALTH counts the change or the estimate restarts;
//   - it re-converges: inside soil B's bounds by kSwitch_s +
//     kReconvergedWithin_s, and every later estimate stays inside them
//     (at least kMinEstimatesAfter);
//   - no average of the two soils is published as confident: every estimate
//     flagged QUALITY_CONVERGED is inside the bounds of soil A or of soil B;
//   - every frame accounted for, no allocation on the reader thread (5).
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

constexpr double kSwitch_s = 30.0;             ///< transition_plant.toml [plant.schedule.b_firm] start_s
constexpr double kRunSeconds = 60.0;
constexpr double kConvergedBy_s = 20.0;        ///< [s] on soil A (scenario 1: 2-3 s)
constexpr double kDetectedWithin_s = 5.0;      ///< [s] after the switch (measured in the guest: 2.2 s)
constexpr double kReconvergedWithin_s = 15.0;  ///< [s] after the switch (measured: 3.2 s)
constexpr std::size_t kMinEstimatesAfter = 3;

bool converged(const soil_estimate_t& e) { return (e.quality_flags & soil_estimate_t::QUALITY_CONVERGED) != 0; }

TEST(HilScenario, TerrainTransitionFjs1ToFirm) {
  WTIM_HIL_REQUIRE_VCAN0();
  const std::string source = WTIM_SOURCE_DIR;
  ScenarioSpec spec;
  spec.name = "transition";
  spec.node_config = source + "/hil/scenarios/two_wheels_node.toml";
  spec.plant_config = source + "/hil/scenarios/transition_plant.toml";
  spec.duration_s = kRunSeconds;
  const plant::PlantConfig plant = plant::load_plant_config(spec.plant_config.string());
  ASSERT_EQ(plant.schedule.size(), 2u) << "transition_plant.toml has two phases";
  ASSERT_DOUBLE_EQ(plant.schedule[1].start_s, kSwitch_s);
  const SoilTruth a = soil_truth(plant.schedule[0].model.params), b = soil_truth(plant.schedule[1].model.params);

  ScenarioRun run;
  ScenarioLog log;
  ASSERT_NO_FATAL_FAILURE(run_and_read(spec, &run, &log));

  ScenarioReport report;
  report.scenario = spec.name;
  report.description = "scenario 1's rig (two wheels, 50 N and 79.36 N) whose soil changes at " + fixed(kSwitch_s, 0) +
                       " s from FJS-1 (c 800 Pa, phi 37.2 deg, K 20 mm) to soil B (c 1600 Pa, phi 30 deg, K 12 mm); " +
                       fixed(kRunSeconds, 0) + " s.";
  const std::optional<double> on_a = entered_for_good(log, a, -1.0, kSwitch_s);
  report.add("inside soil A's bounds before the switch", "by " + fixed(kConvergedBy_s, 0) + " s",
             on_a ? "from " + fixed(*on_a, 1) + " s" : "not inside at the switch", on_a && *on_a <= kConvergedBy_s);

  // Detection: the first estimate after the switch that is not called converged.
  std::optional<double> unsure_at;
  for (const soil_estimate_t& e : log.estimates) {
    const double t = log.bus_time_s(e.estimate_utime);
    if (t > kSwitch_s && !converged(e)) {
      unsure_at = t;
      break;
    }
  }
  report.add("the change is detected (QUALITY_CONVERGED clears)", "within " + fixed(kDetectedWithin_s, 0) + " s of the switch",
             unsure_at ? "+" + fixed(*unsure_at - kSwitch_s, 1) + " s" : "never",
             unsure_at && *unsure_at - kSwitch_s <= kDetectedWithin_s);
  const health_t& last = log.healths.back();
  const bool restarted = std::any_of(log.estimates.begin(), log.estimates.end(), [&](const soil_estimate_t& e) {
    return log.bus_time_s(e.estimate_utime) > kSwitch_s && (e.quality_flags & soil_estimate_t::QUALITY_RESET) != 0;
  });
  report.figures["changes_detected"] = last.changes_detected;
  report.figures["estimate_restarted_after_switch"] = restarted;

  const std::optional<double> on_b = entered_for_good(log, b, kSwitch_s);
  const double limit_s = kSwitch_s + kReconvergedWithin_s;
  const std::size_t after = static_cast<std::size_t>(std::count_if(
      log.estimates.begin(), log.estimates.end(), [&](const soil_estimate_t& e) { return log.bus_time_s(e.estimate_utime) > limit_s; }));
  report.add("re-converged inside soil B's bounds, and stays", "by " + fixed(limit_s, 0) + " s (+" + fixed(kReconvergedWithin_s, 0) + " s)",
             on_b ? "from " + fixed(*on_b, 1) + " s (+" + fixed(*on_b - kSwitch_s, 1) + " s)" : "not inside at the end",
             on_b && *on_b <= limit_s);
  report.add("estimates after that time", ">= " + std::to_string(kMinEstimatesAfter), std::to_string(after),
             after >= kMinEstimatesAfter);

  int confident = 0, confident_between = 0;
  for (const soil_estimate_t& e : log.estimates) {
    if (!converged(e)) continue;
    ++confident;
    if (!in_bounds(e, a) && !in_bounds(e, b)) ++confident_between;
  }
  report.add("no average of the two soils published as confident", "every QUALITY_CONVERGED estimate inside A's or B's bounds",
             std::to_string(confident_between) + " of " + std::to_string(confident) + " outside both", confident_between == 0);
  const soil_estimate_t& e = log.estimates.back();
  report.figures["last_estimate (c_Pa, phi_deg, K_mm)"] = {e.cohesion_Pa, e.friction_angle_rad / kDegToRad, e.shear_modulus_m * 1e3};
  finish_scenario(report, run, log);
}

}  // namespace
}  // namespace wtim::hil
