// wtim-plant as a program: clear errors, a real-time run recorded to a
// candump log, and its LCM inputs in a private network namespace.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "wtim/drivers/candump_log.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/ground_speed_t.hpp"

namespace {

namespace odrive = wtim::drivers::odrive;

struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};

std::string temp_path(const std::string& name) { return std::string(WTIM_BINARY_DIR) + "/tests/plant/tool/" + name; }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `command` through the shell; stdout and stderr to files named after `tag`.
ToolRun run(const std::string& command, const std::string& tag) {
  const std::string out = temp_path(tag + ".out"), err = temp_path(tag + ".err");
  const int status = std::system((command + " >" + out + " 2>" + err).c_str());
  ToolRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string plant_bin() { return WTIM_PLANT_BIN; }
std::string config(const std::string& file) { return std::string(WTIM_SOURCE_DIR) + "/data/plant/" + file; }

bool tools_required() {
  const char* v = std::getenv("WTIM_REQUIRE_TOOLS");
  return v != nullptr && std::string(v) == "1";
}

TEST(WtimPlantTool, MissingInterfaceIsNamed) {
  const ToolRun r =
      run(plant_bin() + " --config " + config("sim_fjs1.toml") + " --interface nosuch0 --no-lcm", "iface");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'nosuch0'"), std::string::npos) << r.err;
}

TEST(WtimPlantTool, ConfigAndFlagErrorsNameTheirKey) {
  const std::string bad = temp_path("bad.toml");
  std::ofstream(bad) << slurp(config("sim_fjs1.toml")) << "\n[plant.wheels.w1]\nnode_id = 1\nindex = 1\nload_N = 60\n"
                     << "torque_constant_Nm_per_A = 0.03\n";
  ToolRun r = run(plant_bin() + " --config " + bad + " --log x.log --no-lcm", "config");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("'plant.wheels.w1.node_id' = 1"), std::string::npos) << r.err;
  r = run(plant_bin() + " --config " + config("sim_fjs1.toml") + " --log x.log --no-lcm --corrupt-pct -3", "flag");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--corrupt-pct"), std::string::npos) << r.err;
}

TEST(WtimPlantTool, ARunToALogCarriesTheRatesAndAccountsForEveryFrame) {
  const std::string log = temp_path("run.log"), truth = temp_path("truth.csv");
  const double duration_s = 1.0;
  const ToolRun r = run(plant_bin() + " --config " + config("sim_fjs1_4wd.toml") + " --no-lcm --log " + log +
                            " --truth-csv " + truth + " --duration 1 --loss-pct 10 --corrupt-pct 2 --flood-load 0.05",
                        "log");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json summary = nlohmann::json::parse(r.out);
  EXPECT_TRUE(summary["faults"]["balanced"].get<bool>());
  std::ifstream in(log);
  wtim::drivers::CandumpReader reader(in);
  wtim::drivers::CandumpRecord record;
  std::map<std::uint32_t, int> per_id;
  int lines = 0;
  while (reader.next(record) == wtim::drivers::CandumpReader::Outcome::kRecord) ++per_id[record.frame.id], ++lines;
  EXPECT_EQ(reader.malformed(), 0u);
  const auto& f = summary["faults"];
  EXPECT_EQ(lines, f["delivered"].get<int>() + f["corrupted"].get<int>() + f["flood"].get<int>());
  // 100 Hz per wheel less 10 % loss, over the run: a loose bound, since the
  // run is paced by the wall clock of a shared machine.
  const double run_s = summary["run_s"].get<double>();
  for (std::uint8_t node = 1; node <= 4; ++node) {
    const int encoder = per_id[odrive::arbitration_id(node, odrive::Command::kGetEncoderEstimates)];
    EXPECT_GT(encoder, 0.7 * 100.0 * run_s) << int(node);
    EXPECT_LT(encoder, 1.0 * 100.0 * run_s + 2) << int(node);
  }
  EXPECT_GE(run_s, duration_s);
  // Ten truth rows per wheel per second, and a header.
  int rows = 0;
  std::ifstream csv(truth);
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_NEAR(rows - 1, 4 * 10 * run_s, 8);
}

TEST(WtimPlantTool, PublishesGroundSpeedOnLcmInAPrivateNetwork) {
  if (std::system("unshare -rn true >/dev/null 2>&1") != 0 || std::system("command -v lcm-logger >/dev/null") != 0) {
    if (tools_required()) FAIL() << "unshare -rn or lcm-logger unavailable but WTIM_REQUIRE_TOOLS=1";
    GTEST_SKIP() << "needs unshare -rn and lcm-logger (liblcm-bin)";
  }
  const std::string lcm_log = temp_path("inputs.lcmlog");
  std::remove(lcm_log.c_str());
  const std::string url = "udpm://239.255.76.67:7667?ttl=0";
  // A script file, so that its $ variables are the inner shell's.
  const std::string script = temp_path("lcm_run.sh");
  std::ofstream(script) << "ip link set lo up && ip route add 224.0.0.0/4 dev lo || exit 90\n"
                        << "lcm-logger --lcm-url='" << url << "' -f " << lcm_log << " & L=$!\n"
                        << "sleep 0.5\n"
                        << plant_bin() << " --config " << config("sim_fjs1.toml") << " --log /dev/null --lcm-url '"
                        << url << "' --inputs-hz 50 --duration 1\n"
                        << "R=$?\nsleep 0.3\nkill -INT $L\nwait $L\nexit $R\n";
  const ToolRun r = run("timeout 20 unshare -rn sh " + script, "lcm");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  lcm::LogFile log(lcm_log, "r");
  ASSERT_TRUE(log.good());
  std::map<std::string, int> per_channel;
  std::int64_t previous_utime = 0;
  for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr; e = log.readNextEvent()) {
    ++per_channel[e->channel];
    if (e->channel != "WTIM_GROUND_SPEED") continue;
    wtim::ground_speed_t msg{};
    ASSERT_EQ(msg.decode(e->data, 0, e->datalen), e->datalen);
    EXPECT_EQ(msg.num_wheels, 1);
    EXPECT_NEAR(msg.v_x_m_s, 0.1, 0.01);  // 0.1 m/s, sigma 0.001 m/s
    EXPECT_TRUE(msg.wheel_valid[0]);
    EXPECT_GT(msg.utime, previous_utime);
    previous_utime = msg.utime;
  }
  EXPECT_NEAR(per_channel["WTIM_GROUND_SPEED"], 50, 8);
  EXPECT_EQ(per_channel["WTIM_DRAWBAR"], per_channel["WTIM_GROUND_SPEED"]);  // the testbed has a force sensor
  EXPECT_EQ(per_channel["WTIM_SINKAGE"], per_channel["WTIM_GROUND_SPEED"]);
}

}  // namespace
