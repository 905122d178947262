// HIL scenario 1 (issue 5): convergence.  wtim-node reads one ODrive wheel
// on vcan0 that wtim-plant drives on FJS-1 through a slip sweep (0.05 ->
// 0.6 -> 0.05 in 20 s), with sensor noise and two effects only the truth
// carries unless the node's config models them.  Pass criterion, in bus
// time (seconds since the first frame on vcan0):
//   the soil estimate is inside issue 3's bounds (phi +- 1.5 deg, K +- 15 %,
//   c within max(0.3 kPa, 30 %)) by kConvergedBy_s, and every estimate
//   published after that stays inside them (at least kMinEstimatesAfter).
// Also: every frame the plant sent reached the node and is accounted for.
// The run's logs (LCM, candump, truth) and report stay in the artefacts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "support/hil_env.hpp"
#include "support/scenario.hpp"
#include "support/scenario_log.hpp"
#include "support/scenario_report.hpp"
#include "wtim/plant/plant_config.h"

namespace wtim::hil {
namespace {

constexpr double kRunSeconds = 150.0;       ///< [s] seven and a half sweep periods
constexpr double kConvergedBy_s = 120.0;    ///< [s] bus time: six sweeps, three windows
constexpr std::size_t kMinEstimatesAfter = 3;
// Issue 3's accuracy bounds.
constexpr double kPhiBound_rad = 1.5 * kDegToRad;
constexpr double kShearModulusBoundRel = 0.15;
constexpr double kCohesionBoundAbs_Pa = 300.0;
constexpr double kCohesionBoundRel = 0.30;

struct Truth {
  double c_Pa, phi_rad, K_m;
};

bool in_bounds(const soil_estimate_t& e, const Truth& t) {
  return std::fabs(e.friction_angle_rad - t.phi_rad) <= kPhiBound_rad &&
         std::fabs(e.shear_modulus_m - t.K_m) <= kShearModulusBoundRel * t.K_m &&
         std::fabs(e.cohesion_Pa - t.c_Pa) <= std::max(kCohesionBoundAbs_Pa, kCohesionBoundRel * t.c_Pa);
}

/// Bus time from which every later estimate is in bounds; nullopt if the last is not.
std::optional<double> entered_for_good(const ScenarioLog& log, const Truth& t) {
  std::optional<double> entered;
  for (const soil_estimate_t& e : log.estimates) {
    if (!in_bounds(e, t)) {
      entered.reset();
    } else if (!entered) {
      entered = log.bus_time_s(e.estimate_utime);
    }
  }
  return entered;
}

std::int64_t rejected_total(const health_t& h) {
  return std::accumulate(std::begin(h.can_rejected), std::end(h.can_rejected), std::int64_t{0});
}

TEST(HilScenario, ConvergenceTwoBallastsFjs1) {
  WTIM_HIL_REQUIRE_VCAN0();
  const std::string source = WTIM_SOURCE_DIR;
  ScenarioSpec spec;
  spec.name = "convergence";
  spec.node_config = source + "/hil/scenarios/convergence_node.toml";
  spec.plant_config = source + "/hil/scenarios/convergence_plant.toml";
  spec.duration_s = kRunSeconds;
  const plant::PlantConfig plant = plant::load_plant_config(spec.plant_config.string());
  const Params<double>& p = plant.truth.params;
  const Truth truth{p[Param::kCohesion], p[Param::kFrictionAngle], p[Param::kShearModulus]};

  const ScenarioRun run = run_scenario(spec);
  ASSERT_TRUE(run.ok()) << run.error << " (artefacts: " << run.dir << ")";
  std::string read_error;
  const ScenarioLog log = read_scenario_log(run, &read_error);
  ASSERT_TRUE(read_error.empty()) << read_error;
  ASSERT_FALSE(log.estimates.empty()) << "no WTIM_SOIL_ESTIMATE in " << run.lcm_log;
  ASSERT_FALSE(log.healths.empty()) << "no WTIM_HEALTH in " << run.lcm_log;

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

  // The shutdown flush is the last health message: it counts every frame.
  const health_t& h = log.healths.back();
  const std::int64_t accounted = h.can_frames_accepted + rejected_total(h) + h.can_error_frames;
  const std::optional<std::int64_t> sent = plant_frames_written(run.plant_out);
  ASSERT_TRUE(sent) << "no JSON summary in " << run.plant_out;
  report.add("frames the plant sent reach the node", "all", std::to_string(h.can_frames_received) + " of " +
                 std::to_string(*sent), h.can_frames_received == *sent);
  report.add("every received frame accounted for", "accepted + rejected + error = received",
             std::to_string(accounted) + " = " + std::to_string(h.can_frames_received),
             accounted == h.can_frames_received);

  const soil_estimate_t& last = log.estimates.back();
  report.figures["bus_duration_s"] = log.bus_duration_s();
  report.figures["candump_frames"] = log.bus_frames;
  report.figures["estimates"] = log.estimates.size();
  report.figures["last_c_Pa (value, sigma, truth)"] = {last.cohesion_Pa, last.cohesion_sigma_Pa, truth.c_Pa};
  report.figures["last_phi_deg (value, sigma, truth)"] = {last.friction_angle_rad / kDegToRad, last.friction_angle_sigma_rad / kDegToRad,
                                    truth.phi_rad / kDegToRad};
  report.figures["last_K_mm (value, sigma, truth)"] = {last.shear_modulus_m * 1e3, last.shear_modulus_sigma_m * 1e3, truth.K_m * 1e3};
  // Samples the node dropped, counted, while its estimator was busy (see hil/README.md).
  report.figures["node_queue_overflows"] = h.queue_overflows;
  report.figures["node_wheel_samples"] = h.can_measurements;
  report.figures["estimator_step_time_s"] = h.estimator_step_time_s;
  report.figures["node_cpu_load"] = h.cpu_load;
  if (const auto latency = node_latency(run.node_out)) {
    report.figures["latency_can_frame_to_estimate_p50_ms"] = latency->p50_ms;
    report.figures["latency_can_frame_to_estimate_p99_ms"] = latency->p99_ms;
  }
  report.write(run.dir);

  for (const Criterion& c : report.criteria) {
    EXPECT_TRUE(c.passed) << c.name << ": limit " << c.limit << ", measured " << c.measured << " (report: "
                          << (run.dir / "report.md") << ")";
  }
}

}  // namespace
}  // namespace wtim::hil
