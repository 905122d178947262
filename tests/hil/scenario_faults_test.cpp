// HIL scenario 3 (issue 5): faults.  Scenario 1's rig (two wheels on FJS-1,
// hil/scenarios/convergence_plant.toml and two_wheels_node.toml), with
// wtim-plant's fault injector doing one fault after another on vcan0:
//
//   bus time [s]   fault
//   15 - 25        20 % of the plant's frames lost
//   30             the bus stalls for 200 ms (frames held, then released)
//   34             wheel 0's controller reboots: silent 6 s, then idle, then closed loop
//   43 - 50        1 % of the plant's frames corrupted (wrong DLC, or a NaN float)
//   55 - 62        foreign ids at 90 % of a 500 kbit/s bus
//
// Pass criteria, in bus time (seconds since the first frame on vcan0) and in
// frame counts:
//   - the node runs through it all: it exits 0, and WTIM_HEALTH never falls
//     silent for longer than kMaxHealthGap_s;
//   - WTIM_HEALTH reports each fault within kReportedWithin_s of its onset:
//     loss as wheel_frame_loss >= kLossReported on both wheels (and no such
//     loss before the first fault); the stall as a watchdog trip on both
//     wheels; the reboot as a trip on wheel 0 (and its return, in idle, as a
//     drive reset on wheel 0 only); the
//     corruption and the flood as rejects by reason;
//   - rejects by reason equal what the plant did: wrong_length = frames given
//     a wrong DLC, not_finite = frames given a NaN, unknown_node = flood frames;
//   - estimates stay bounded and flagged: all finite; after kConvergedBy_s
//     each confident one (QUALITY_CONVERGED, without QUALITY_STALE_INPUT) is
//     inside issue 3's bounds; those published while wheel 0 is down all
//     carry QUALITY_STALE_INPUT, and there is one;
//   - every frame written to vcan0 reaches the node and is accounted for, and
//     the reader thread makes no heap allocation (scenario 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/hil_env.hpp"
#include "support/rig_headroom.hpp"
#include "support/scenario.hpp"
#include "support/scenario_checks.hpp"
#include "support/scenario_log.hpp"
#include "support/scenario_report.hpp"
#include "wtim/drivers/reject_reason.hpp"
#include "wtim/plant/plant_config.h"

namespace wtim::hil {
namespace {

constexpr double kRunSeconds = 66.0;
constexpr double kLossFrom_s = 15.0, kLossUntil_s = 25.0, kLossPct = 20.0;
constexpr double kStallAt_s = 30.0, kStallMs = 200.0;
constexpr double kRebootAt_s = 34.0, kRebootMs = 6000.0;  ///< silent 6 s: rebooted, waiting to be re-enabled
constexpr int kRebootWheel = 0;
constexpr double kCorruptFrom_s = 43.0, kCorruptUntil_s = 50.0, kCorruptPct = 1.0;
constexpr double kFloodFrom_s = 55.0, kFloodUntil_s = 62.0, kFloodLoad = 0.9, kBitrate_bps = 500000.0;

constexpr double kReportedWithin_s = 2.0;  ///< [s] bus time from a fault's onset to the health that shows it
/// [s] The node publishes health at 2 Hz between solves; under TCG one solve
/// (after a fault, an acquisition of 20 iterations) holds it up to ~3 s.
constexpr double kMaxHealthGap_s = 5.0;
constexpr double kLossReported = 0.1;      ///< [-] wheel_frame_loss that reports the 20 % loss
constexpr double kConvergedBy_s = 10.0;    ///< [s] scenario 1 converges in 2-3 s

std::vector<std::string> fault_flags() {
  auto s = [](double v) { return fixed(v, 3); };
  return {"--loss-pct", s(kLossPct), "--loss-from", s(kLossFrom_s), "--loss-until", s(kLossUntil_s),
          "--stall-at", s(kStallAt_s), "--stall-ms", s(kStallMs),
          "--reboot-at", s(kRebootAt_s), "--reboot-ms", s(kRebootMs), "--reboot-wheel", std::to_string(kRebootWheel),
          "--corrupt-pct", s(kCorruptPct), "--corrupt-from", s(kCorruptFrom_s), "--corrupt-until", s(kCorruptUntil_s),
          "--flood-load", s(kFloodLoad), "--bitrate", s(kBitrate_bps), "--flood-from", s(kFloodFrom_s),
          "--flood-until", s(kFloodUntil_s)};
}

double health_time_s(const ScenarioLog& log, const health_t& h) { return log.bus_time_s(h.utime); }

/// Bus time of the first health at or after `from_s` for which `shows` holds.
std::optional<double> first_report(const ScenarioLog& log, double from_s, const std::function<bool(const health_t&)>& shows) {
  for (const health_t& h : log.healths) {
    const double t = health_time_s(log, h);
    if (t >= from_s && shows(h)) return t;
  }
  return std::nullopt;
}

/// The last health before `t_s` (the state a fault starts from); the first one if none.
const health_t& health_before(const ScenarioLog& log, double t_s) {
  const health_t* before = &log.healths.front();
  for (const health_t& h : log.healths) {
    if (health_time_s(log, h) < t_s) before = &h;
  }
  return *before;
}

void add_reported(ScenarioReport& report, const std::string& fault, double onset_s, const std::optional<double>& at_s) {
  report.add(fault + " reported in WTIM_HEALTH", "within " + fixed(kReportedWithin_s, 1) + " s of " + fixed(onset_s, 1) + " s",
             at_s ? "at " + fixed(*at_s, 2) + " s (+" + fixed(*at_s - onset_s, 2) + " s)" : "never",
             at_s && *at_s - onset_s <= kReportedWithin_s);
}

std::int64_t reason(const health_t& h, drivers::RejectReason r) { return h.can_rejected[static_cast<std::size_t>(r)]; }

void check_health_reports(ScenarioReport& report, const ScenarioLog& log) {
  const auto both_lossy = [](const health_t& h) { return h.wheel_frame_loss[0] >= kLossReported && h.wheel_frame_loss[1] >= kLossReported; };
  add_reported(report, "20 % frame loss", kLossFrom_s, first_report(log, kLossFrom_s, both_lossy));
  int false_alarms = 0;
  double loss_sum = 0.0;
  int loss_n = 0;
  for (const health_t& h : log.healths) {
    const double t = health_time_s(log, h);
    if (t > 1.0 && t < kLossFrom_s && both_lossy(h)) ++false_alarms;
    if (t > kLossFrom_s + 1.0 && t < kLossUntil_s) {
      loss_sum += 0.5 * (h.wheel_frame_loss[0] + h.wheel_frame_loss[1]);
      ++loss_n;
    }
  }
  report.add("no loss reported before the first fault", "0 health messages", std::to_string(false_alarms), false_alarms == 0);
  report.figures["reported_frame_loss_mean_during_loss"] = loss_n > 0 ? loss_sum / loss_n : -1.0;

  // By the frames' kernel stamps: under TCG a solve holds the estimation
  // thread, and its live watchdog, for longer than the stall lasts.
  const health_t& pre_stall = health_before(log, kStallAt_s);
  add_reported(report, "200 ms bus stall (a frame gap on both wheels)", kStallAt_s, first_report(log, kStallAt_s, [&](const health_t& h) {
                 return h.wheel_frame_gaps[0] > pre_stall.wheel_frame_gaps[0] &&
                        h.wheel_frame_gaps[1] > pre_stall.wheel_frame_gaps[1];
               }));
  const health_t& pre_reboot = health_before(log, kRebootAt_s);
  add_reported(report, "controller reboot: wheel 0 silent (watchdog trip)", kRebootAt_s,
               first_report(log, kRebootAt_s, [&](const health_t& h) {
                 return h.wheel_stale_events[kRebootWheel] > pre_reboot.wheel_stale_events[kRebootWheel] &&
                        h.wheel_stale[kRebootWheel];
               }));
  const double back_s = kRebootAt_s + 1e-3 * kRebootMs;
  add_reported(report, "controller back, idle (drive reset)", back_s, first_report(log, back_s, [&](const health_t& h) {
                 return h.wheel_drive_resets[kRebootWheel] > pre_reboot.wheel_drive_resets[kRebootWheel];
               }));
  const health_t& last = log.healths.back();
  report.add("drive resets: the rebooted wheel only", "wheel 0: 1, wheel 1: 0",
             std::to_string(last.wheel_drive_resets[0]) + ", " + std::to_string(last.wheel_drive_resets[1]),
             last.wheel_drive_resets[0] == 1 && last.wheel_drive_resets[1] == 0);
  report.figures["watchdog_trips_per_wheel"] = {last.wheel_stale_events[0], last.wheel_stale_events[1]};
  report.figures["frame_gaps_per_wheel"] = {last.wheel_frame_gaps[0], last.wheel_frame_gaps[1]};
  // The soil never changes here: a change the detector reports is a false
  // alarm that some fault provoked (its estimates restart, flagged unconverged).
  report.figures["changes_detected (false alarms)"] = last.changes_detected;

  const health_t& pre_corrupt = health_before(log, kCorruptFrom_s);
  add_reported(report, "1 % corrupted frames", kCorruptFrom_s, first_report(log, kCorruptFrom_s, [&](const health_t& h) {
                 return reason(h, drivers::RejectReason::kWrongLength) + reason(h, drivers::RejectReason::kNotFinite) >
                        reason(pre_corrupt, drivers::RejectReason::kWrongLength) + reason(pre_corrupt, drivers::RejectReason::kNotFinite);
               }));
  const health_t& pre_flood = health_before(log, kFloodFrom_s);
  add_reported(report, "90 % bus load of foreign ids", kFloodFrom_s, first_report(log, kFloodFrom_s, [&](const health_t& h) {
                 return reason(h, drivers::RejectReason::kUnknownNode) > reason(pre_flood, drivers::RejectReason::kUnknownNode);
               }));
  double max_gap_s = 0.0;
  for (std::size_t i = 1; i < log.healths.size(); ++i) {
    max_gap_s = std::max(max_gap_s, health_time_s(log, log.healths[i]) - health_time_s(log, log.healths[i - 1]));
  }
  report.add("the node keeps publishing health", "gaps <= " + fixed(kMaxHealthGap_s, 1) + " s", "largest " + fixed(max_gap_s, 2) + " s",
             max_gap_s <= kMaxHealthGap_s);
}

/// The node's rejects by reason against the plant's own count of what it did.
void check_rejects_match_the_plant(ScenarioReport& report, const ScenarioRun& run, const ScenarioLog& log) {
  std::ifstream in(run.plant_out);
  const nlohmann::json plant = nlohmann::json::parse(in, nullptr, false);
  const health_t& h = log.healths.back();
  const auto count = [&](const char* key) -> std::int64_t {
    return !plant.is_discarded() && plant.contains("faults") ? plant["faults"].value(key, std::int64_t{-1}) : -1;
  };
  const auto match = [&](const std::string& what, std::int64_t node, std::int64_t sent) {
    report.add(what, "node = plant", std::to_string(node) + " = " + std::to_string(sent), sent > 0 && node == sent);
  };
  match("rejected wrong_length = frames given a wrong DLC", reason(h, drivers::RejectReason::kWrongLength), count("corrupted_dlc"));
  match("rejected not_finite = frames given a NaN", reason(h, drivers::RejectReason::kNotFinite), count("corrupted_nan"));
  match("rejected unknown_node = flood frames", reason(h, drivers::RejectReason::kUnknownNode), count("flood"));
  report.figures["plant_frames_lost"] = count("dropped_loss");
  report.figures["plant_frames_stalled"] = count("stalled");
}

bool finite(const soil_estimate_t& e) {
  return std::isfinite(e.cohesion_Pa) && std::isfinite(e.friction_angle_rad) && std::isfinite(e.shear_modulus_m) &&
         std::isfinite(e.cohesion_sigma_Pa) && std::isfinite(e.friction_angle_sigma_rad) && std::isfinite(e.shear_modulus_sigma_m);
}

void check_estimates(ScenarioReport& report, const ScenarioLog& log, const SoilTruth& truth, double stale_s) {
  int not_finite = 0, confident_out = 0, down = 0, down_unflagged = 0;
  // Wheel 0 is surely stale from one timeout after it falls silent until it is back in closed loop.
  const double down_from_s = kRebootAt_s + 2.0 * stale_s, down_until_s = kRebootAt_s + 1e-3 * kRebootMs;
  for (const soil_estimate_t& e : log.estimates) {
    const double t = log.bus_time_s(e.utime);
    const bool flagged = (e.quality_flags & soil_estimate_t::QUALITY_STALE_INPUT) != 0;
    const bool confident = !flagged && (e.quality_flags & soil_estimate_t::QUALITY_CONVERGED) != 0;
    if (!finite(e)) ++not_finite;
    if (t > kConvergedBy_s && confident && !in_bounds(e, truth)) ++confident_out;
    if (t > down_from_s && t < down_until_s) {
      ++down;
      if (!flagged) ++down_unflagged;
    }
  }
  report.add("estimates finite (value and sigma)", "all", std::to_string(log.estimates.size() - not_finite) + " of " +
             std::to_string(log.estimates.size()), not_finite == 0);
  report.add("confident estimates (converged, not stale) inside issue 3's bounds", "all after " + fixed(kConvergedBy_s, 0) + " s",
             std::to_string(confident_out) + " outside", confident_out == 0);
  report.add("estimates while wheel 0 is down carry QUALITY_STALE_INPUT",
             "all, at least one (" + fixed(down_from_s, 1) + "-" + fixed(down_until_s, 1) + " s)",
             std::to_string(down - down_unflagged) + " of " + std::to_string(down), down > 0 && down_unflagged == 0);
}

TEST(HilScenario, FaultsOneAfterAnother) {
  WTIM_HIL_REQUIRE_VCAN0();
  const std::string source = WTIM_SOURCE_DIR;
  ScenarioSpec spec;
  spec.name = "faults";
  spec.node_config = source + "/hil/scenarios/two_wheels_node.toml";
  spec.plant_config = source + "/hil/scenarios/convergence_plant.toml";
  spec.duration_s = kRunSeconds;
  spec.plant_flags = fault_flags();
  const plant::PlantConfig plant = plant::load_plant_config(spec.plant_config.string());
  const SoilTruth truth = soil_truth(plant.truth.params);
  constexpr double kNodeStale_s = 0.1;  // two_wheels_node.toml [node] wheel_stale_s

  ScenarioRun run;
  ScenarioLog log;
  ASSERT_NO_FATAL_FAILURE(run_and_read(spec, &run, &log));

  ScenarioReport report;
  report.scenario = spec.name;
  report.description =
      "scenario 1's rig (two wheels on FJS-1) with one fault after another: 20 % loss (15-25 s), a 200 ms stall (30 s), "
      "a controller reboot (34 s, silent 6 s), 1 % corrupted frames (43-50 s), foreign ids at 90 % of 500 kbit/s (55-62 s); " +
      fixed(kRunSeconds, 0) + " s.";
  check_health_reports(report, log);
  check_rejects_match_the_plant(report, run, log);
  check_estimates(report, log, truth, kNodeStale_s);
  finish_scenario(report, run, log);
}

}  // namespace
}  // namespace wtim::hil
