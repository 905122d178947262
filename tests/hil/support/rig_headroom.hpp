// Whether the rig itself kept up, apart from the product's verdict (issue 14,
// "The HIL rig under a loaded host").  The scenarios' criteria are in bus
// time, but a guest starved of host CPU still falls behind: its plant and its
// node are descheduled, samples queue up and are dropped.  Such a run says
// nothing about the product, so it is reported as "rig too slow", a failure
// in CI (WTIM_REQUIRE_VCAN=1) and a skip elsewhere, and never as a pass or a
// product failure.
//
// Two measurements:
//   - the guest's headroom, once per HIL run: hil.prepare_guest runs
//     hil/measure_slowdown.sh, which writes <build>/hil/slowdown/slowdown.json
//     (the same CPU work timed on the host and in the guest);
//   - the node's own lag during each scenario: samples its bounded queue
//     dropped, and the gap between an estimate's newest frame (its kernel
//     stamp, log time) and its publication (processing time).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "scenario.hpp"
#include "scenario_log.hpp"
#include "scenario_report.hpp"

namespace wtim::hil {

/// Beyond this slowdown of the guest against the host (the larger of the
/// evaluation and the solve ratio) the node's solves cannot keep up with a
/// 10 Hz window under the guest's solver budgets.  Measured, the ratio is
/// 25x on a quiet machine and 46-50x with other builds running (hil/README.md,
/// "Timing under emulation").
constexpr double kMaxGuestSlowdown = 60.0;
/// Beyond this gap (p99 over the run) between a frame's arrival and the
/// estimate that holds it, the node is behind the bus, not merely slow:
/// twice the guest's latency budget (scenario 4, 1 s p99), and 20x the p99
/// measured on a quiet machine (30-90 ms, hil/reports/).  A p99, so that one
/// long multi-start does not count as the rig falling behind.
constexpr double kMaxNodeLag_s = 2.0;

struct RigHeadroom {
  std::optional<double> guest_slowdown;  ///< from slowdown.json; nullopt: not measured (native vcan0)
  double node_lag_p99_s = 0.0;           ///< [s] p99 over estimates of publication - newest frame
  long queue_overflows = 0;              ///< samples the node's queue dropped
  std::string too_slow;                  ///< "rig too slow: ..." or empty when the rig kept up
};

/// The slowdown file hil.prepare_guest writes: <build>/hil/slowdown/slowdown.json.
std::filesystem::path slowdown_file();

/// The larger of the evaluation and solve slowdowns in `path`; nullopt if
/// the file is missing or unreadable.
std::optional<double> read_guest_slowdown(const std::filesystem::path& path);

/// The rig's headroom during `run`, from the slowdown file and the log.
RigHeadroom measure_rig_headroom(const ScenarioLog& log, std::optional<double> guest_slowdown);

/// Measures the rig and records it in `report` (its figures, and
/// report.rig_too_slow when it fell behind; write_and_expect acts on that).
void check_rig(ScenarioReport& report, const ScenarioLog& log);

}  // namespace wtim::hil
