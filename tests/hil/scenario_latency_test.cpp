// HIL scenario 4 (issue 5): latency from a CAN frame to the LCM estimate
// that contains it, under four wheels at 100 Hz (the built-in sim rover:
// hil/scenarios/four_wheels_node.toml against data/plant/rover4_rear_heavy.toml,
// 840 frames/s on vcan0).  The node measures it per estimate, from the
// kernel's receive stamp of the newest frame in it to its publication, and
// prints p50/p99 at exit; the test writes them to its report.
//
// Two halves, each a test of its own:
//   HilScenario.LatencyFourWheels100Hz  on vcan0 (in the QEMU guest under
//     TCG: not representative of hardware, and labelled so).  Its p50/p99 are
//     figures of the report, not criteria: under TCG the node needs most of
//     an emulated CPU, and a guest that near saturation has a tail set by the
//     emulator (p99 14 ms to 1.2 s, p50 12-304 ms, over the 17 HIL runs on
//     record, 13-24 December; CI failed once at 1206 ms).  Criteria: at least
//     kMinEstimates estimates, every frame accounted for, no allocation on the
//     reader thread.  A sample dropped by the node's queue there is the rig
//     falling behind (support/rig_headroom.hpp).
//   HostTransport.LatencyFourWheels100Hz  on the host, the same config with
//     wtim-node --sim (the same plant over an in-process socketpair of real
//     struct can_frame): the product's figure, without emulation.  Criteria:
//     p99 <= kHostP99Limit_ms, no sample dropped by the node's queue.
// The host limit bounds the solve behind an estimate (an acquisition solve of
// up to 20 iterations) plus one 100 ms block of samples: the budget a control
// loop would be given, 8x what the host measures (bench/python/
// bench_node_latency.py is the benchmark).
#include <gtest/gtest.h>

#include "support/child_process.hpp"
#include "support/hil_env.hpp"
#include "support/rig_headroom.hpp"
#include "support/scenario.hpp"
#include "support/scenario_checks.hpp"
#include "support/scenario_log.hpp"
#include "support/scenario_report.hpp"

namespace wtim::hil {
namespace {

constexpr double kRunSeconds = 30.0;
constexpr std::size_t kMinEstimates = 20;
constexpr double kHostP99Limit_ms = 250.0;
constexpr int kHostGuardMs = 120000;          ///< hang guard only
constexpr double kGuestContactPeriod_s = 0.02;  ///< wtim-plant --contact-period in the guest

std::string config_path() { return std::string(WTIM_SOURCE_DIR) + "/hil/scenarios/four_wheels_node.toml"; }

const char* kDescription =
    "the built-in sim rover: four ODrive wheels at 100 Hz (encoder, Iq, heartbeat: 840 frames/s), rear-heavy, on FJS-1";

void add_latency(ScenarioReport& report, const std::optional<NodeLatency>& latency, double limit_ms) {
  report.add("latency, CAN frame -> LCM estimate, p99", "<= " + fixed(limit_ms, 0) + " ms",
             latency ? fixed(latency->p99_ms, 1) + " ms (p50 " + fixed(latency->p50_ms, 1) + " ms)" : "no summary",
             latency && latency->p99_ms <= limit_ms);
  if (latency) {
    report.figures["latency_can_frame_to_estimate_p50_ms"] = latency->p50_ms;
    report.figures["latency_can_frame_to_estimate_p99_ms"] = latency->p99_ms;
  }
}

TEST(HilScenario, LatencyFourWheels100Hz) {
  WTIM_HIL_REQUIRE_VCAN0();
  ScenarioSpec spec;
  spec.name = "latency";
  spec.node_config = config_path();
  spec.plant_config = std::string(WTIM_SOURCE_DIR) + "/data/plant/rover4_rear_heavy.toml";
  spec.duration_s = kRunSeconds;
  // Under TCG a contact solve per message (840/s) is more than the plant can
  // emulate in real time; solved at 50 Hz per wheel it keeps up, and its
  // telemetry still goes out at 100 Hz.
  spec.plant_flags = {"--contact-period", fixed(kGuestContactPeriod_s, 3)};
  ScenarioRun run;
  ScenarioLog log;
  ASSERT_NO_FATAL_FAILURE(run_and_read(spec, &run, &log));

  ScenarioReport report;
  report.scenario = spec.name;
  report.description = std::string(kDescription) + ", on vcan0; " + fixed(kRunSeconds, 0) + " s. The host-transport figure is scenario latency_host.";
  // Written (issue 5: "p99 ... written to the test's report"), and the node
  // must have printed it; under TCG it is no verdict (see the top).
  const std::optional<NodeLatency> latency = node_latency(run.node_out);
  report.add("latency, CAN frame -> LCM estimate, printed by the node (TCG: a figure, not a verdict)", "printed",
             latency ? "p50 " + fixed(latency->p50_ms, 1) + " ms, p99 " + fixed(latency->p99_ms, 1) + " ms"
                     : "no summary",
             latency.has_value());  // its figures: finish_scenario
  // A p99 of a handful of estimates says nothing: the plant must keep up
  // (ground speed on time) for the node to use its samples and solve.
  report.add("estimates behind the percentiles", ">= " + std::to_string(kMinEstimates), std::to_string(log.estimates.size()),
             log.estimates.size() >= kMinEstimates);
  finish_scenario(report, run, log);
}

TEST(HostTransport, LatencyFourWheels100Hz) {
  const std::filesystem::path dir = artefact_dir() / "latency_host";
  std::filesystem::create_directories(dir);
  const std::string node = std::string(WTIM_BINARY_DIR) + "/bin/wtim-node";
  // A private network namespace with a multicast route: udpm works without
  // touching the host's network (as tests/node/e2e do).
  const std::string script = "ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec " + node + " --sim --config " +
                             config_path() + " --duration " + fixed(kRunSeconds, 0) + " --quiet";
  ChildProcess p({"unshare", "-rn", "sh", "-c", script}, dir / "node.out", dir / "node.err");
  ASSERT_EQ(p.wait(kHostGuardMs), 0) << "wtim-node --sim failed (see " << dir / "node.err" << ")";

  ScenarioReport report;
  report.scenario = "latency_host";
  report.description = std::string(kDescription) + ", the same config over the host transport (wtim-node --sim); " +
                       fixed(kRunSeconds, 0) + " s.";
  report.ran_on = "the host, no emulation: the node's CAN path over an in-process socketpair of struct can_frame";
  add_latency(report, node_latency(dir / "node.out"), kHostP99Limit_ms);
  // In the guest a dropped sample is the rig falling behind (check_rig); here,
  // with no emulation, it is the product's.
  const std::optional<long> overflows = node_queue_overflows(dir / "node.out");
  report.add("no sample dropped by the node's queue", "0 overflows", overflows ? std::to_string(*overflows) : "no summary",
             overflows && *overflows == 0);
  ScenarioRun host;
  host.dir = dir;
  write_and_expect(report, host);
}

}  // namespace
}  // namespace wtim::hil
