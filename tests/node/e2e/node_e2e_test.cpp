// wtim-node end to end: the real binary publishes over udpm inside a private
// network namespace (unshare -rn, lo up, a multicast route), the real
// lcm-logger records it, and the log is read back with lcm::LogFile and the
// generated types.  Skips without unshare or lcm-logger unless
// WTIM_REQUIRE_TOOLS=1.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "shell_support.h"

#include "wtim/health_t.hpp"
#include "wtim/io/lcm_log.h"
#include "wtim/lcm_inputs/channels.h"
#include "wtim/node/node_config.h"
#include "wtim/sim/sim_settings.h"
#include "wtim/plant/plant_config.h"
#include "wtim/soil_estimate_t.hpp"
#include "wtim/traction_ff_t.hpp"
#include "wtim/wheel_state_t.hpp"

namespace wtim::node {
namespace {

namespace fs = std::filesystem;

constexpr double kRunSeconds = 30.0;
const std::string kNode = std::string(WTIM_BINARY_DIR) + "/bin/wtim-node";

const std::string kLoggerUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

#define REQUIRE_TOOLS()                                                                                \
  do {                                                                                                 \
    if (!test::lcm_tools_available() && test::tools_required()) {                                       \
      FAIL() << "lcm-logger, ip or unshare -rn missing, WTIM_REQUIRE_TOOLS=1";                          \
    }                                                                                                  \
    if (!test::lcm_tools_available()) {                                                                \
      GTEST_SKIP() << "needs lcm-logger (liblcm-bin), iproute2 and unshare -rn (WTIM_REQUIRE_TOOLS=1 to fail)"; \
    }                                                                                                  \
  } while (0)

using test::kNetns;
using test::scratch;
using test::shell;
using test::ShellResult;

struct Log {
  std::vector<soil_estimate_t> estimates;
  std::vector<health_t> healths;
  std::vector<traction_ff_t> feed_forwards;
  std::vector<wheel_state_t> wheel_states;
};

template <typename T>
void decode_into(const lcm::LogEvent* e, std::vector<T>* out) {
  T m{};
  ASSERT_GE(m.decode(e->data, 0, e->datalen), 0) << "undecodable " << e->channel;
  out->push_back(m);
}

Log read_log(const fs::path& path) {
  Log log;
  lcm::LogFile file(path.string(), "r");
  EXPECT_TRUE(file.good()) << path;
  while (const lcm::LogEvent* e = file.readNextEvent()) {
    if (e->channel == channel::kSoilEstimate) decode_into(e, &log.estimates);
    if (e->channel == channel::kHealth) decode_into(e, &log.healths);
    if (e->channel == channel::kTractionFf) decode_into(e, &log.feed_forwards);
    if (e->channel == channel::kWheelState) decode_into(e, &log.wheel_states);
  }
  return log;
}

template <typename T>
void expect_no_gaps(const std::vector<T>& v, const char* what) {
  for (std::size_t i = 1; i < v.size(); ++i) EXPECT_EQ(v[i].sequence, v[i - 1].sequence + 1) << what << " #" << i;
}

TEST(NodeEndToEnd, PublishesEveryChannelWithoutLossAndConvergesToThePlantSoil) {
  REQUIRE_TOOLS();
  const fs::path dir = scratch("sim");
  const fs::path log_path = dir / "node.lcmlog";
  std::ostringstream cmd;
  // The logger's socket buffer: a loaded CI machine can deschedule it for
  // longer than the kernel's default 212 kB holds at ~400 messages/s.
  cmd << kNetns << "lcm-logger --lcm-url=\"" << kLoggerUrl << "\" -f " << log_path << " & LOGGER=$!; sleep 0.5; " << kNode << " --sim --quiet --duration "
      << kRunSeconds << "; CODE=$?; sleep 0.3; kill -INT $LOGGER; wait $LOGGER; exit $CODE'";
  const ShellResult r = shell(cmd.str(), dir);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("summary:"), std::string::npos) << r.out;
  const Log log = read_log(log_path);

  // Nothing lost between the node and the logger: sequence numbers are contiguous.
  expect_no_gaps(log.estimates, "soil estimate");
  expect_no_gaps(log.healths, "health");
  expect_no_gaps(log.feed_forwards, "traction ff");
  std::map<int, std::vector<wheel_state_t>> per_wheel;
  for (const wheel_state_t& w : log.wheel_states) per_wheel[w.wheel_index].push_back(w);
  const NodeConfig config = load_node_config(std::string(WTIM_SOURCE_DIR) + "/data/node/sim.toml");
  ASSERT_EQ(per_wheel.size(), config.wheels.num_wheels);

  // Counts per second of run: the configured rates.
  const plant::PlantConfig plant =
      plant::load_plant_config(sim::load_sim_settings(std::string(WTIM_SOURCE_DIR) + "/data/node/sim.toml").plant_path);
  constexpr double kRateTol = 0.1;
  for (const auto& [wheel, states] : per_wheel) {
    expect_no_gaps(states, "wheel state");
    // The estimator's samples: block means at sample_rate_hz (the first
    // samples, before the watchdog has seen the wheel, are sent one by one).
    const auto used = std::count_if(states.begin(), states.end(), [](const wheel_state_t& w) {
      return (w.flags & (wheel_state_t::FLAG_STALE | wheel_state_t::FLAG_MISALIGNED)) == 0;
    });
    EXPECT_NEAR(used / kRunSeconds, config.sample_rate_hz, kRateTol * config.sample_rate_hz) << wheel;
  }
  EXPECT_NEAR(log.healths.size() / kRunSeconds, config.rates.health_hz, kRateTol * config.rates.health_hz + 0.1);
  EXPECT_LE(log.estimates.size() / kRunSeconds, config.rates.soil_estimate_hz * (1 + kRateTol));
  EXPECT_GT(log.estimates.size(), 0u);

  // The estimate converges to the plant's soil (issue 3's bounds).
  ASSERT_FALSE(log.estimates.empty());
  const soil_estimate_t& last = log.estimates.back();
  const Params<double>& truth = plant.truth.params;
  EXPECT_NEAR(last.friction_angle_rad, truth[Param::kFrictionAngle], 1.5 * kPi / 180.0);
  EXPECT_NEAR(last.shear_modulus_m, truth[Param::kShearModulus], 0.15 * truth[Param::kShearModulus]);
  EXPECT_NEAR(last.cohesion_Pa, truth[Param::kCohesion], std::max(300.0, 0.3 * truth[Param::kCohesion]));
  // The last health message is the shutdown flush: it counts every frame.
  ASSERT_FALSE(log.healths.empty());
  const health_t& h = log.healths.back();
  std::int64_t rejected = 0;
  for (std::int64_t c : h.can_rejected) rejected += c;
  EXPECT_EQ(h.can_frames_received, h.can_frames_accepted + rejected + h.can_error_frames);
  EXPECT_EQ(h.queue_overflows, 0);
}

TEST(NodeEndToEnd, SigintStopsCleanlyAndFlushes) {
  REQUIRE_TOOLS();
  const fs::path dir = scratch("sigint");
  const ShellResult r = shell(kNetns + "timeout --preserve-status -s INT 4 " + kNode + " --sim --quiet'", dir);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("summary:"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("failed; stopping"), std::string::npos) << r.out;
}

TEST(NodeEndToEnd, NoMulticastRouteSaysHowToFixIt) {
  REQUIRE_TOOLS();
  const fs::path dir = scratch("noroute");
  const ShellResult r = shell("unshare -rn " + kNode + " --sim --duration 1", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("multicast route"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ip route add 224.0.0.0/4"), std::string::npos) << r.out;
}

// --lcm-url file://: the node's estimation thread and its fast path both
// publish, through one writer of the file (two instances each opened it for
// writing and overwrote each other's events).
TEST(NodeEndToEnd, AFileUrlLogsEveryChannelWithoutCorruption) {
  const fs::path dir = scratch("filelog");
  const fs::path log = dir / "out.lcmlog";
  const ShellResult r = shell(kNode + " --sim --duration 4 --quiet --lcm-url 'file://" + log.string() + "?mode=w'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  LcmLogReader reader;
  std::string error;
  ASSERT_TRUE(reader.open(log.string(), &error)) << error;
  std::map<std::string, int> events;
  LcmLogEvent e;
  while (reader.next(&e)) ++events[e.channel];
  EXPECT_TRUE(reader.corruptions().empty()) << reader.corruptions().size() << " corrupt regions";
  EXPECT_GT(events[channel::kTractionFf], 1000) << "the fast path, on every raw sample";
  EXPECT_GT(events[channel::kSoilEstimate], 3);
  EXPECT_GT(events[channel::kHealth], 3);
}

TEST(NodeEndToEnd, AMalformedUdpmAddressIsNamedAsSuch) {
  const fs::path dir = scratch("badudpm");
  const ShellResult r = shell(kNode + " --sim --duration 1 --lcm-url udpm://999.1.1.1:7667", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("IPv4 multicast address"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("ip route add"), std::string::npos) << "a route would not help: " << r.out;
}

TEST(NodeEndToEnd, BadCommandLinesAndConfigsAreNamed) {
  const fs::path dir = scratch("badcli");
  ShellResult r = shell(kNode, dir);
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--config"), std::string::npos) << r.out;
  r = shell(kNode + " --sim --duration -3", dir);
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("--duration"), std::string::npos) << r.out;
  const fs::path bad = dir / "bad.toml";
  std::ofstream(bad) << "[node]\nhealth_hz = -1\n";
  r = shell(kNode + " --config " + bad.string(), dir);
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.out.find("is required but missing"), std::string::npos) << r.out;  // the first missing key is named
}

TEST(NodeEndToEnd, CheckConfigValidatesTheRobotTemplateWithoutABus) {
  const fs::path dir = scratch("checkconfig");
  const std::string robot = std::string(WTIM_SOURCE_DIR) + "/data/node/robot.toml";
  ShellResult r = shell(kNode + " --check-config " + robot, dir);
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("CAN interface can0"), std::string::npos) << r.out;  // named, not opened
  EXPECT_NE(r.out.find("wheel 0: node id 1, direction -1 (mirrored)"), std::string::npos) << r.out;
  std::ifstream in(robot);
  std::stringstream text;
  text << in.rdbuf();
  std::string bad = text.str();
  bad.replace(bad.find("node_ids = [1, 2, 3, 4]"), 23, "node_ids = [1, 2, 3, 100]");
  std::ofstream(dir / "bad_ids.toml") << bad;
  r = shell(kNode + " --check-config " + (dir / "bad_ids.toml").string(), dir);
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.out.find("'wheels.node_ids' entry 3 must be a CAN Simple (ODrive) node id 0..63, got 100"),
            std::string::npos)
      << r.out;
  // A bus that is not there, and an LCM URL that cannot be opened: one line each,
  // naming the key, and a non-zero exit.
  std::string missing = text.str();
  missing.replace(missing.find("interface = \"can0\""), 18, "interface = \"nosuchcan0\"");
  std::ofstream(dir / "no_bus.toml") << missing;
  r = shell(kNode + " --config " + (dir / "no_bus.toml").string() + " --lcm-url memq://", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("key 'can.interface' = 'nosuchcan0'"), std::string::npos) << r.out;
  r = shell(kNode + " --sim --duration 1 --lcm-url bogus://", dir);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("'node.lcm_url'"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace wtim::node
