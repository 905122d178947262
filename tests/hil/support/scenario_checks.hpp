// What every HIL scenario checks and reports the same way: the soil against
// issue 3's bounds, every frame accounted for, the CAN reader thread's heap
// allocations during the run (scenario 5), and the node's own figures.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>

#include "scenario.hpp"
#include "scenario_log.hpp"
#include "scenario_report.hpp"
#include "wtim/params.h"

namespace wtim::hil {

/// Issue 3's accuracy bounds, from the one parameter table (params.h):
/// phi +- 1.5 deg, K +- 15 %, c within max(0.3 kPa, 30 %).
inline double accuracy_bound(Param p, double truth_si) { return param_info(p).accuracy.two_sigma_at(truth_si); }

struct SoilTruth {
  double c_Pa = 0.0, phi_rad = 0.0, K_m = 0.0;
};
SoilTruth soil_truth(const Params<double>& p);
bool in_bounds(const soil_estimate_t& e, const SoilTruth& t);

/// Bus time from which every estimate published after `from_s` [s bus time]
/// and before `until_s` is in bounds of `t`; nullopt if the last one is not.
std::optional<double> entered_for_good(const ScenarioLog& log, const SoilTruth& t, double from_s = -1.0,
                                       double until_s = std::numeric_limits<double>::infinity());

std::int64_t rejected_total(const health_t& h);

/// Runs `spec` and reads its logs into `run` and `log`; a fatal test failure
/// (use under ASSERT_NO_FATAL_FAILURE) when the run or its logs fail, or
/// hold no soil estimate or no health message.
void run_and_read(const ScenarioSpec& spec, ScenarioRun* run, ScenarioLog* log);

/// Writes the report and fails the test on each criterion that failed; when
/// the rig fell behind (report.rig_too_slow, see check_rig) it fails with that
/// message under WTIM_REQUIRE_VCAN=1 and skips otherwise, judging nothing.
void write_and_expect(const ScenarioReport& report, const ScenarioRun& run);

/// What every scenario ends with, after its own criteria and figures:
/// - frame accounting: every frame written to vcan0 received by the node or
///   counted as a kernel drop (the node's exit summary against the plant's),
///   and every received frame accepted or rejected by reason (the last health);
/// - the heap allocations of the node's CAN reader thread (scenario 5's
///   LD_PRELOAD probe, from the thread's first loop to the node's exit);
/// - the figures every report has (bus, estimates, queue, step time, CPU,
///   latency), the rig check, then write_and_expect.
void finish_scenario(ScenarioReport& report, const ScenarioRun& run, const ScenarioLog& log);

}  // namespace wtim::hil
