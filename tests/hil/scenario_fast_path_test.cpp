// HIL scenario 6 (issue 17, item 7): the feed-forward fast path on vcan0.
// The built-in sim rover (four ODrive wheels at 100 Hz, rear-heavy, FJS-1;
// hil/scenarios/four_wheels_node.toml with WTIM_TRACTION_FF on every sample)
// drives for 30 s of bus time; at 20 s the test commands a target-slip step
// 0.2 -> 0.4 on WTIM_COMMAND.  Under TCG the criteria are frame counts and
// bus time, as in the other scenarios:
//  - one WTIM_TRACTION_FF per wheel sample (encoder frame) from the first on;
//  - the rate holds while the solver is busy: in the bus second before each
//    soil estimate (a solve just ended) as many messages as samples, to 90 %;
//  - the torque follows the step: every wheel's target slip reads 0.4 within
//    10 samples (0.1 s of bus time) after the command, with a larger torque;
//  - every frame accounted for, no allocation on the CAN reader thread.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "support/hil_env.hpp"
#include "text_file.h"
#include "support/rig_headroom.hpp"
#include "support/scenario.hpp"
#include "support/scenario_checks.hpp"
#include "support/scenario_log.hpp"
#include "support/scenario_report.hpp"
#include "wtim/command_t.hpp"

namespace wtim::hil {
namespace {

constexpr double kRunSeconds = 30.0;
constexpr double kStepAfter_s = 20.0;     ///< [s] wall time after the plant's start, ~ bus time (the plant runs in real time)
constexpr double kStepTarget = 0.4;       ///< from [node] target_slip = 0.2
/// [s] bus time: ten samples of a wheel at 100 Hz.  The command reaches the
/// fast path's own LCM subscription, not the estimation thread (which may be
/// in a solve of up to a second here, with the guest's raised budgets).
constexpr double kStepLimit_s = 0.1;
constexpr double kPerSampleLimit = 0.95;  ///< messages per wheel sample after the first, over the run
constexpr double kBusyLimit = 0.90;       ///< the same, in the second before each estimate
constexpr double kGuestContactPeriod_s = 0.02;  ///< wtim-plant --contact-period in the guest (as scenario 4)

/// four_wheels_node.toml with WTIM_TRACTION_FF on every raw sample (the product's default).
std::filesystem::path fast_path_config(const std::filesystem::path& dir) {
  std::string s = ::wtim::test::read_text_file(std::string(WTIM_SOURCE_DIR) + "/hil/scenarios/four_wheels_node.toml");
  const std::string from = "traction_ff_hz = 2.0";
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << "four_wheels_node.toml no longer sets " << from;
  if (at != std::string::npos) s.replace(at, from.size(), "traction_ff_hz = 0.0");
  const std::filesystem::path out = dir / "fast_path_node.toml";
  std::filesystem::create_directories(dir);
  std::ofstream(out) << s;
  return out;
}

std::size_t samples_between(const ScenarioLog& log, double from_s, double to_s) {
  std::size_t n = 0;
  for (std::int64_t ns : log.encoder_frame_ns) {
    const double t = static_cast<double>(ns - log.bus_start_ns) * 1e-9;
    n += t >= from_s && t < to_s ? 1 : 0;
  }
  return n;
}

std::size_t messages_between(const ScenarioLog& log, double from_s, double to_s) {
  std::size_t n = 0;
  for (const traction_ff_t& m : log.feed_forwards) {
    const double t = log.bus_time_s(m.source_utime);
    n += t >= from_s && t < to_s ? 1 : 0;
  }
  return n;
}

TEST(HilScenario, FastPathKeepsItsRateAndFollowsATargetSlipStep) {
  WTIM_HIL_REQUIRE_VCAN0();
  ScenarioSpec spec;
  spec.name = "fast_path";
  spec.node_config = fast_path_config(artefact_dir() / spec.name);
  spec.plant_config = std::string(WTIM_SOURCE_DIR) + "/data/plant/rover4_rear_heavy.toml";
  spec.duration_s = kRunSeconds;
  spec.plant_flags = {"--contact-period", std::to_string(kGuestContactPeriod_s)};
  std::int64_t command_utime = 0;
  spec.during = [&] {
    std::this_thread::sleep_for(std::chrono::duration<double>(kStepAfter_s));
    lcm::LCM lcm(spec.lcm_url);
    command_t c{};
    c.utime = std::chrono::duration_cast<std::chrono::microseconds>(
                  std::chrono::system_clock::now().time_since_epoch()).count();
    c.command_id = 6;
    c.command = command_t::COMMAND_SET_TARGET_SLIP;
    c.num_wheels = 4;
    for (int w = 0; w < 4; ++w) c.target_slip[w] = kStepTarget;
    if (lcm.good() && lcm.publish("WTIM_COMMAND", &c) == 0) command_utime = c.utime;
  };
  ScenarioRun run;
  ScenarioLog log;
  ASSERT_NO_FATAL_FAILURE(run_and_read(spec, &run, &log));

  ScenarioReport report;
  report.scenario = spec.name;
  report.description = "the built-in sim rover: four ODrive wheels at 100 Hz, rear-heavy, on FJS-1, WTIM_TRACTION_FF "
                       "on every raw sample; a target-slip step 0.2 -> 0.4 commanded at " +
                       fixed(kStepAfter_s, 0) + " s; " + fixed(kRunSeconds, 0) + " s on vcan0";
  const bool have = !log.feed_forwards.empty();
  const double first_s = have ? log.bus_time_s(log.feed_forwards.front().source_utime) : 0.0;
  const std::size_t samples = samples_between(log, first_s, log.bus_duration_s() + 1.0);
  const double ratio = samples > 0 ? static_cast<double>(log.feed_forwards.size()) / samples : 0.0;
  report.add("WTIM_TRACTION_FF per wheel sample, from the first", ">= " + fixed(kPerSampleLimit, 2),
             have ? fixed(ratio, 3) + " (" + std::to_string(log.feed_forwards.size()) + " of " +
                        std::to_string(samples) + ")" : "no message",
             have && ratio >= kPerSampleLimit);
  double worst = 1e9;
  for (const soil_estimate_t& e : log.estimates) {
    const double t = log.bus_time_s(e.utime);
    if (t - 1.0 < first_s) continue;
    const std::size_t n = samples_between(log, t - 1.0, t);
    if (n > 0) worst = std::min(worst, static_cast<double>(messages_between(log, t - 1.0, t)) / n);
  }
  report.add("the same in the bus second before each soil estimate (the solver busy)", ">= " + fixed(kBusyLimit, 2),
             worst < 1e9 ? fixed(worst, 3) : "no estimate", worst < 1e9 && worst >= kBusyLimit);

  // The step: the last message before it, and the first that carries the new target on every wheel.
  const traction_ff_t* before = nullptr;
  const traction_ff_t* after = nullptr;
  for (const traction_ff_t& m : log.feed_forwards) {
    bool stepped = m.num_wheels == 4;
    for (int w = 0; w < m.num_wheels; ++w) stepped = stepped && m.target_slip[w] == kStepTarget && m.valid[w];
    if (!stepped) before = &m;
    if (stepped) {
      after = &m;
      break;
    }
  }
  const bool commanded = command_utime != 0;
  const double delay_s = commanded && after ? static_cast<double>(after->utime - command_utime) * 1e-6 : 1e9;
  report.add("every wheel's target slip reads the commanded 0.4", "<= " + fixed(kStepLimit_s, 2) + " s after",
             !commanded ? "the command was not sent" : after ? fixed(delay_s, 3) + " s" : "never",
             commanded && after && delay_s <= kStepLimit_s);
  bool larger = before != nullptr && after != nullptr;
  std::string torques;
  for (int w = 0; larger && w < 4; ++w) {
    larger = larger && before->valid[w] && after->torque_for_target_slip_Nm[w] > before->torque_for_target_slip_Nm[w];
    torques += (w ? ", " : "") + fixed(before->torque_for_target_slip_Nm[w], 3) + " -> " +
               fixed(after->torque_for_target_slip_Nm[w], 3);
  }
  report.add("its torque for the target slip rises on every wheel [N.m]", "larger after", larger ? torques : "no",
             larger);
  report.figures["feed_forwards"] = static_cast<double>(log.feed_forwards.size());
  report.figures["feed_forward_per_sample"] = ratio;
  finish_scenario(report, run, log);
}

}  // namespace
}  // namespace wtim::hil
