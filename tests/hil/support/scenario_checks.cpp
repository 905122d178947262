#include "scenario_checks.hpp"

#include "rig_headroom.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numeric>

#include <nlohmann/json.hpp>

namespace wtim::hil {

SoilTruth soil_truth(const Params<double>& p) {
  return SoilTruth{p[Param::kCohesion], p[Param::kFrictionAngle], p[Param::kShearModulus]};
}

bool in_bounds(const soil_estimate_t& e, const SoilTruth& t) {
  return std::fabs(e.friction_angle_rad - t.phi_rad) <= accuracy_bound(Param::kFrictionAngle, t.phi_rad) &&
         std::fabs(e.shear_modulus_m - t.K_m) <= accuracy_bound(Param::kShearModulus, t.K_m) &&
         std::fabs(e.cohesion_Pa - t.c_Pa) <= accuracy_bound(Param::kCohesion, t.c_Pa);
}

std::optional<double> entered_for_good(const ScenarioLog& log, const SoilTruth& t, double from_s, double until_s) {
  std::optional<double> entered;
  for (const soil_estimate_t& e : log.estimates) {
    const double at_s = log.bus_time_s(e.estimate_utime);
    if (at_s <= from_s || at_s >= until_s) continue;
    if (!in_bounds(e, t)) {
      entered.reset();
    } else if (!entered) {
      entered = at_s;
    }
  }
  return entered;
}

std::int64_t rejected_total(const health_t& h) {
  return std::accumulate(std::begin(h.can_rejected), std::end(h.can_rejected), std::int64_t{0});
}

namespace {

void add_frame_accounting(ScenarioReport& report, const ScenarioRun& run, const ScenarioLog& log) {
  const health_t& h = log.healths.back();
  const std::int64_t accounted = h.can_frames_accepted + rejected_total(h) + h.can_error_frames;
  const std::optional<std::int64_t> sent = plant_frames_written(run.plant_out);
  // The node's own final counts, not the last logged WTIM_HEALTH's: that one
  // may be up to 1/health_hz old when lcm-logger was signalled before it read
  // the node's last (CI, 2026-12-23: 24841 of 25198 frames, all received).
  // The socket's receive queue may overflow under emulation (the reader not
  // scheduled): such frames are lost before the node can read them, so they
  // count only if the kernel's drop count (SO_RXQ_OVFL) has them.
  const std::optional<NodeFrameCounts> node = node_frame_counts(run.node_out);
  report.add("frames written to vcan0: received by the node, or counted as kernel drops", "received + kernel drops = written",
             (node ? std::to_string(node->received) + " + " + std::to_string(node->kernel_drops)
                   : std::string("? (no node summary)")) +
                 " = " + (sent ? std::to_string(*sent) : "? (no plant summary)"),
             node && sent && node->received + node->kernel_drops == *sent);
  report.figures["node_kernel_drops"] = node ? node->kernel_drops : -1;
  // The health is a snapshot of counters taken together: it must add up whenever it was taken.
  report.add("every received frame accounted for (the last WTIM_HEALTH)", "accepted + rejected + error = received",
             std::to_string(accounted) + " = " + std::to_string(h.can_frames_received),
             accounted == h.can_frames_received);
}

void add_reader_allocations(ScenarioReport& report, const ScenarioRun& run) {
  std::ifstream in(run.alloc_probe_json);
  const nlohmann::json probe = nlohmann::json::parse(in, nullptr, false);
  const bool read = !probe.is_discarded() && probe.contains("allocations") && probe.contains("threads_watched");
  const int watched = read ? probe["threads_watched"].get<int>() : 0;
  const long allocations = read ? probe["allocations"].get<long>() : -1;
  report.add("the probe watched the CAN reader thread", "1 thread named wtim-can-rx",
             read ? std::to_string(watched) : "no probe report (" + run.alloc_probe_json.string() + ")", watched == 1);
  report.add("heap allocations on the CAN reader thread (scenario 5)", "0, from its first loop to the node's exit",
             read ? std::to_string(allocations) : "?", read && allocations == 0);
  if (read) report.figures["reader_first_allocation_bytes"] = probe.value("first_allocation_bytes", -1L);
}

void add_node_figures(ScenarioReport& report, const ScenarioRun& run, const ScenarioLog& log) {
  const health_t& h = log.healths.back();
  report.figures["bus_duration_s"] = log.bus_duration_s();
  report.figures["candump_frames"] = log.bus_frames;
  report.figures["estimates"] = log.estimates.size();
  // Samples the node dropped, counted, while its estimator was busy (see hil/README.md).
  report.figures["node_queue_overflows"] = h.queue_overflows;
  report.figures["node_wheel_samples"] = h.can_measurements;
  report.figures["estimator_step_time_s"] = h.estimator_step_time_s;
  report.figures["node_cpu_load"] = h.cpu_load;
  if (const auto latency = node_latency(run.node_out)) {
    report.figures["latency_can_frame_to_estimate_p50_ms"] = latency->p50_ms;
    report.figures["latency_can_frame_to_estimate_p99_ms"] = latency->p99_ms;
  }
}

}  // namespace

void run_and_read(const ScenarioSpec& spec, ScenarioRun* run, ScenarioLog* log) {
  *run = run_scenario(spec);
  ASSERT_TRUE(run->ok()) << run->error << " (artefacts: " << run->dir << ")";
  std::string read_error;
  *log = read_scenario_log(*run, &read_error);
  ASSERT_TRUE(read_error.empty()) << read_error;
  ASSERT_FALSE(log->estimates.empty()) << "no WTIM_SOIL_ESTIMATE in " << run->lcm_log;
  ASSERT_FALSE(log->healths.empty()) << "no WTIM_HEALTH in " << run->lcm_log;
}

void write_and_expect(const ScenarioReport& report, const ScenarioRun& run) {
  report.write(run.dir);
  if (!report.rig_too_slow.empty()) {
    // Not a product verdict either way: CI must have a rig that keeps up.
    const char* required = std::getenv("WTIM_REQUIRE_VCAN");
    if (required != nullptr && std::string(required) == "1") {
      ADD_FAILURE() << report.rig_too_slow << " (WTIM_REQUIRE_VCAN=1; report: " << (run.dir / "report.md") << ")";
    } else {
      GTEST_SKIP() << report.rig_too_slow << " (report: " << (run.dir / "report.md") << ")";
    }
    return;
  }
  for (const Criterion& c : report.criteria) {
    EXPECT_TRUE(c.passed) << c.name << ": limit " << c.limit << ", measured " << c.measured << " (report: "
                          << (run.dir / "report.md") << ")";
  }
}

void finish_scenario(ScenarioReport& report, const ScenarioRun& run, const ScenarioLog& log) {
  add_frame_accounting(report, run, log);
  add_reader_allocations(report, run);
  add_node_figures(report, run, log);
  check_rig(report, log);
  write_and_expect(report, run);
}

}  // namespace wtim::hil
