// wtim-node's other modes end to end: --replay of a candump log and an LCM
// log recorded from wtim-plant, and --calibrate-drivetrain on the lifted
// simulated plant.  The replay needs lcm-logger and unshare -rn (skips
// without them unless WTIM_REQUIRE_TOOLS=1).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "shell_support.h"
#include "wtim/config/config_reader.h"
#include <nlohmann/json.hpp>

#include "wtim/node/bus_probe.h"
#include "wtim/node/replay.h"
#include "wtim/plant/plant_config.h"

namespace wtim::node {
namespace {

namespace fs = std::filesystem;

const std::string kBin = std::string(WTIM_BINARY_DIR) + "/bin/";
const std::string kData = std::string(WTIM_SOURCE_DIR) + "/data/";
using test::kNetns;
using test::scratch;
using test::shell;
using test::ShellResult;

/// The last printed estimate's value of `key` ("c", "phi", "K").
double last_estimate(const std::string& out, const std::string& key) {
  const std::regex re(key + " = ([-0-9.]+) \\+-");
  double value = NAN;
  for (std::sregex_iterator it(out.begin(), out.end(), re), end; it != end; ++it) value = std::stod((*it)[1]);
  return value;
}

double toml_number(const std::string& out, const std::string& key) {
  const std::regex re(key + " = ([-0-9.e]+)");
  std::smatch m;
  return std::regex_search(out, m, re) ? std::stod(m[1]) : NAN;
}

TEST(NodeReplay, ARecordedRunReplaysDeterministicallyToThePlantSoil) {
  if (!test::lcm_tools_available()) {
    if (test::tools_required()) FAIL() << "lcm-logger or unshare -rn missing, WTIM_REQUIRE_TOOLS=1";
    GTEST_SKIP() << "needs lcm-logger (liblcm-bin) and unshare -rn (WTIM_REQUIRE_TOOLS=1 to fail)";
  }
  const fs::path dir = scratch("replay");
  const std::string plant = kData + "plant/rover4_rear_heavy.toml";
  const fs::path bus = dir / "bus.log", inputs = dir / "inputs.lcmlog";
  std::ostringstream record;
  record << kNetns << "lcm-logger -f " << inputs << " & L=$!; sleep 0.5; " << kBin << "wtim-plant --config " << plant
         << " --log " << bus << " --duration 30; sleep 0.3; kill -INT $L; wait $L'";
  const ShellResult rec = shell(record.str(), dir);
  ASSERT_EQ(rec.exit_code, 0) << rec.out;

  const std::string replay = kBin + "wtim-node --config " + kData + "node/sim.toml --lcm-url memq:// --replay " +
                             bus.string() + " --replay-lcm " + inputs.string();
  const ShellResult a = shell(replay, dir), b = shell(replay, dir);
  ASSERT_EQ(a.exit_code, 0) << a.out;
  // Same logs, same estimates: the replay runs on recorded time.
  const auto estimates = [](const std::string& s) { return s.substr(0, s.find("summary:")); };
  EXPECT_EQ(estimates(a.out), estimates(b.out));
  const plant::PlantConfig truth = plant::load_plant_config(plant);
  const Params<double>& p = truth.truth.params;
  EXPECT_NEAR(last_estimate(a.out, "phi"), p[Param::kFrictionAngle] * 180.0 / kPi, 1.5) << a.out;
  EXPECT_NEAR(last_estimate(a.out, "K") * 1e-3, p[Param::kShearModulus], 0.15 * p[Param::kShearModulus]);
  EXPECT_NEAR(last_estimate(a.out, "c"), p[Param::kCohesion], std::max(300.0, 0.3 * p[Param::kCohesion]));

  // A damaged log: the bad line is named, skipped and the exit code says so.
  const fs::path damaged = dir / "damaged.log";
  fs::copy_file(bus, damaged);
  std::ofstream(damaged, std::ios::app) << "(1.0) can0 12G#00\n";
  const ShellResult d = shell(kBin + "wtim-node --config " + kData + "node/sim.toml --lcm-url memq:// --quiet --replay " +
                                  damaged.string(),
                              dir);
  EXPECT_EQ(d.exit_code, kReplaySkippedInput) << d.out;
  EXPECT_NE(d.out.find("damaged.log:"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find("skipped"), std::string::npos) << d.out;
  EXPECT_NE(d.out.find(", 1 malformed lines,"), std::string::npos) << "the summary counts it: " << d.out;

  // A corrupt LCM log (issue 14, item 2): the first event's data length
  // 0x7fffffff made liblcm's reader write through NULL.  Now it is named by
  // its byte offset, skipped, and the replay goes on from the next event.
  const fs::path corrupt = dir / "corrupt.lcmlog";
  fs::copy_file(inputs, corrupt);
  {
    std::fstream f(corrupt, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(24);
    f.write("\x7f\xff\xff\xff", 4);
  }
  const ShellResult c = shell(kBin + "wtim-node --config " + kData + "node/sim.toml --lcm-url memq:// --replay " +
                                  bus.string() + " --replay-lcm " + corrupt.string(),
                              dir);
  EXPECT_EQ(c.exit_code, kReplaySkippedInput) << c.out;
  EXPECT_NE(c.out.find(" corrupt ("), std::string::npos) << "the summary counts it: " << c.out;
  EXPECT_NE(c.out.find("corrupt.lcmlog: byte 0: corrupt (a data length of 2147483647"), std::string::npos) << c.out;
  EXPECT_FALSE(std::isnan(last_estimate(c.out, "phi"))) << "no estimate after the corrupt event: " << c.out;
}

// Issue 14, item 1: one bad timestamp ahead of a paced replay once made it
// sleep for 54 years, deaf to SIGINT and SIGTERM.  The jump is reported with
// its line and not slept through, and a signal ends a paced replay at once.
TEST(NodeReplay, APacedReplaySkipsATimeJumpAndStopsOnSigterm) {
  if (!test::lcm_tools_available()) {
    if (test::tools_required()) FAIL() << "lcm-logger or unshare -rn missing, WTIM_REQUIRE_TOOLS=1";
    GTEST_SKIP() << "needs unshare -rn for wtim-plant (WTIM_REQUIRE_TOOLS=1 to fail)";
  }
  const fs::path dir = scratch("replay_pace");
  const fs::path bus = dir / "bus.log", jumped = dir / "jumped.log";
  const ShellResult rec = shell(kNetns + kBin + "wtim-plant --config " + kData + "plant/rover4_rear_heavy.toml --log " +
                                    bus.string() + " --duration 3'",
                                dir);
  ASSERT_EQ(rec.exit_code, 0) << rec.out;
  {
    std::ofstream out(jumped);
    out << "(0000000000.000000) can0 021#0000000008000100\n";
    std::ifstream in(bus);
    std::string line;
    for (int i = 0; i < 2000 && std::getline(in, line); ++i) out << line << "\n";
  }
  const std::string node = kBin + "wtim-node --config " + kData + "node/sim.toml --lcm-url memq:// --quiet --replay ";
  // 2000 frames of a four-wheel bus are about 1 s of log time.
  const ShellResult paced = shell("timeout -k 5 20 " + node + jumped.string() + " --replay-speed 1", dir);
  EXPECT_EQ(paced.exit_code, 0) << paced.out;
  EXPECT_NE(paced.out.find("jumped.log: line 2: log time jumps +"), std::string::npos) << paced.out;
  // Issue 14, item 8: time running backwards used to leave 0 of 8400 frames
  // used with exit 0 and no word.
  const fs::path reversed = dir / "reversed.log";
  {
    std::ifstream in(bus);
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::ofstream out(reversed);
    for (auto it = lines.rbegin(); it != lines.rend(); ++it) out << *it << "\n";
  }
  const ShellResult back = shell(node + reversed.string(), dir);
  EXPECT_EQ(back.exit_code, 4) << back.out;
  EXPECT_NE(back.out.find(" frames usable (time runs backwards at line "), std::string::npos) << back.out;
  // SIGTERM after 1 s of a 3 s paced replay: timeout says 124 when the node
  // stopped on the signal, 137 when it had to be killed 5 s later.
  const ShellResult stopped = shell("timeout -k 5 1 " + node + bus.string() + " --replay-speed 1", dir);
  EXPECT_EQ(stopped.exit_code, 124) << stopped.out;
}

TEST(NodeCalibration, TheLiftedPlantsDrivetrainLossIsRecovered) {
  const fs::path dir = scratch("calibration");
  const ShellResult r = shell(kBin + "wtim-node --sim --calibrate-drivetrain", dir);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const ConfigReader plant = ConfigReader::from_file(kData + "plant/rover4_rear_heavy.toml");
  const double tc = plant.number("plant.effects.drivetrain_friction.coulomb_Nm");
  const double bv = plant.number("plant.effects.drivetrain_friction.viscous_Nm_s");
  // The plant's current noise scatters the means; 15 % is several sigmas
  // of the printed fit at the default sweep.
  constexpr double kRelTol = 0.15;
  EXPECT_NEAR(toml_number(r.out, "coulomb_Nm"), tc, kRelTol * tc) << r.out;
  EXPECT_NEAR(toml_number(r.out, "viscous_Nm_s"), bv, kRelTol * bv) << r.out;
  EXPECT_NE(r.out.find("[effects.drivetrain_friction]"), std::string::npos);
  // The printed table is a valid config fragment.
  const ConfigReader fragment = ConfigReader::from_string(r.out, "calibration");
  EXPECT_TRUE(fragment.has("effects.drivetrain_friction.coulomb_Nm"));
}

/// data/node/sim.toml with `from` replaced by `to`, and its plant by an
/// absolute path, so that the copy works from a scratch directory.
std::string sim_toml_with(const std::string& from, const std::string& to) {
  std::ifstream in(kData + "node/sim.toml");
  std::stringstream s;
  s << in.rdbuf();
  std::string t = s.str();
  const auto swap = [&t](const std::string& a, const std::string& b) {
    const auto at = t.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    if (at != std::string::npos) t.replace(at, a.size(), b);
  };
  swap(from, to);
  swap("plant = \"../plant/rover4_rear_heavy.toml\"", "plant = \"" + kData + "plant/rover4_rear_heavy.toml\"");
  return t;
}

TEST(NodeProbe, TheSimulatedBusCarriesWhatTheConfigNeedsAndAMissingNodeIsNamed) {
  // --probe listens and prints JSON; exit 0 when every needed message came.
  const fs::path dir = scratch("probe");
  const ShellResult ok = shell(kBin + "wtim-node --sim --probe 1", dir);
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  const auto r = nlohmann::json::parse(ok.out.substr(ok.out.find('{')));
  EXPECT_TRUE(r["complete"].get<bool>());
  EXPECT_TRUE(r["missing"].empty());
  EXPECT_EQ(r["protocol"], "odrive");
  // A config naming a node the bus does not have: exit 6, the node named.
  const fs::path config = dir / "extra_node.toml";
  std::ofstream(config) << sim_toml_with("node_ids      = [1, 2, 3, 4]", "node_ids      = [1, 2, 3, 9]");
  const ShellResult missing = shell(kBin + "wtim-node --sim --config " + config.string() + " --probe 1", dir);
  EXPECT_EQ(missing.exit_code, kProbeIncomplete) << missing.out;
  const auto m = nlohmann::json::parse(missing.out.substr(missing.out.find('{')));
  ASSERT_FALSE(m["missing"].empty()) << missing.out;
  EXPECT_EQ(m["missing"][0]["node_id"], 9);
}

}  // namespace
}  // namespace wtim::node
