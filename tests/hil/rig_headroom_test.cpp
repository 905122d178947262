// The HIL rig check (support/rig_headroom.hpp) on made-up logs: it must call
// a starved rig "too slow" on each of its three signs, and say nothing about
// a rig that kept up.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "support/rig_headroom.hpp"

namespace wtim::hil {
namespace {

constexpr std::int64_t kUs = 1000000;

ScenarioLog log_with(std::int64_t lag_us, std::int64_t overflows) {
  ScenarioLog log;
  // 200 estimates, the last 3 of them late: beyond the 1 % the p99 forgives.
  for (int i = 0; i < 200; ++i) {
    soil_estimate_t e{};
    e.estimate_utime = (10 + i) * kUs;
    e.utime = e.estimate_utime + (i >= 197 ? lag_us : 50000);
    log.estimates.push_back(e);
  }
  health_t h{};
  h.queue_overflows = overflows;
  log.healths.push_back(h);
  return log;
}

TEST(RigHeadroom, AQuietRigKeptUp) {
  const RigHeadroom rig = measure_rig_headroom(log_with(80000, 0), 25.0);
  EXPECT_TRUE(rig.too_slow.empty()) << rig.too_slow;
  EXPECT_DOUBLE_EQ(rig.node_lag_p99_s, 0.08);
}

TEST(RigHeadroom, EachSignAloneIsEnough) {
  const RigHeadroom slow_guest = measure_rig_headroom(log_with(80000, 0), 95.0);
  EXPECT_EQ(slow_guest.too_slow, "rig too slow: guest slowdown 95x, limit 60x");
  const RigHeadroom dropped = measure_rig_headroom(log_with(80000, 1800), 25.0);
  EXPECT_EQ(dropped.too_slow, "rig too slow: the node's queue dropped 1800 samples");
  const RigHeadroom behind = measure_rig_headroom(log_with(7500000, 0), std::nullopt);
  EXPECT_EQ(behind.too_slow, "rig too slow: the node fell 7.5 s behind the bus (p99), limit 2.0 s");
}

TEST(RigHeadroom, OneLongSolveIsNotTheRigFallingBehind) {
  ScenarioLog log = log_with(50000, 0);
  log.estimates.back().utime += 40 * kUs;  // one multi-start of 40 s guest time
  EXPECT_TRUE(measure_rig_headroom(log, 50.0).too_slow.empty());
}

TEST(RigHeadroom, JustInsideTheLimitsItKeptUp) {
  const auto lag_us = static_cast<std::int64_t>(kMaxNodeLag_s * kUs) - 1;
  EXPECT_TRUE(measure_rig_headroom(log_with(lag_us, 0), kMaxGuestSlowdown).too_slow.empty());
}

TEST(RigHeadroom, ReadsTheLargerSlowdownOfTheProbe) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "wtim_rig_headroom_test.json";
  std::ofstream(path) << R"({"slowdown": {"eval_ns": 31.5, "solve_ns": 42.0, "syscall_ns": 7.0}})";
  EXPECT_EQ(read_guest_slowdown(path), 42.0);
  std::ofstream(path) << R"({"slowdown": {"eval_ns": 31.5}})";
  EXPECT_EQ(read_guest_slowdown(path), std::nullopt);
  std::ofstream(path) << "not json";
  EXPECT_EQ(read_guest_slowdown(path), std::nullopt);
  std::filesystem::remove(path);
  EXPECT_EQ(read_guest_slowdown(path), std::nullopt);
}

}  // namespace
}  // namespace wtim::hil
