#include "scenario.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <thread>

#include "child_process.hpp"
#include "hil_env.hpp"

namespace wtim::hil {
namespace {

namespace fs = std::filesystem;

// Hang guards for the tools under emulation, in host wall-clock time.
constexpr int kBindGuardMs = 30000;
constexpr int kStopGuardMs = 60000;
constexpr double kPlantEndGuardFactor = 4.0;  ///< the plant runs in real time: 4x its duration is a hang
constexpr int kPlantEndGuardExtraMs = 60000;
constexpr int kCandumpReceiveBufferBytes = 8 << 20;

/// UDP sockets bound to LCM's udpm port, from /proc/net/udp: the logger and
/// the node show up here once subscribed.
int udp_sockets_on_port(int port) {
  std::ifstream in("/proc/net/udp");
  std::string line;
  std::getline(in, line);  // header
  int count = 0;
  char wanted[8];
  std::snprintf(wanted, sizeof(wanted), ":%04X", port);
  while (std::getline(in, line)) {
    const std::size_t local = line.find(':', line.find(':') + 1);  // "sl: local_address" -> the address's ':'
    if (local != std::string::npos && line.compare(local, 5, wanted) == 0) ++count;
  }
  return count;
}

int lcm_port(const std::string& url) {
  const std::size_t colon = url.rfind(':');
  return colon == std::string::npos ? 7667 : std::atoi(url.c_str() + colon + 1);
}

std::string binary(const std::string& name) { return std::string(WTIM_BINARY_DIR) + "/bin/" + name; }

}  // namespace

ScenarioRun run_scenario(const ScenarioSpec& spec) {
  ScenarioRun run;
  run.dir = artefact_dir() / spec.name;
  fs::create_directories(run.dir);
  run.lcm_log = run.dir / "lcm.log";
  run.candump_log = run.dir / "candump.log";
  run.truth_csv = run.dir / "truth.csv";
  run.node_out = run.dir / "node.out";
  run.plant_out = run.dir / "plant.out";
  run.alloc_probe_json = run.dir / "alloc_probe.json";
  const int port = lcm_port(spec.lcm_url);

  const int udp_before = udp_sockets_on_port(port);
  ChildProcess logger({"lcm-logger", "-q", "-f", "--lcm-url=" + spec.lcm_url, run.lcm_log.string()},
                      run.dir / "lcm-logger.out", run.dir / "lcm-logger.err");
  const int can_before = can_receivers("vcan0");
  // A large receive buffer: under emulation candump is descheduled for long
  // stretches, and the default buffer would drop frames from the recording.
  ChildProcess candump({"candump", "-L", "-r", std::to_string(kCandumpReceiveBufferBytes), "vcan0"}, run.candump_log,
                       run.dir / "candump.err");
  if (!logger.running() || !candump.running()) {
    run.error = "cannot start the recorders: " + logger.error() + " " + candump.error();
    return run;
  }
  if (!wait_until([&] { return udp_sockets_on_port(port) > udp_before && can_receivers("vcan0") > can_before; },
                  kBindGuardMs)) {
    run.error = "lcm-logger or candump did not bind (see lcm-logger.err, candump.err)";
    return run;
  }

  const int udp_recorders = udp_sockets_on_port(port);
  const int can_recorders = can_receivers("vcan0");
  // env(1) execs the node in its own process: the signals below reach it.
  ChildProcess node({"env", std::string("LD_PRELOAD=") + WTIM_ALLOC_PROBE_PATH,
                     "WTIM_ALLOC_PROBE_OUT=" + run.alloc_probe_json.string(), binary("wtim-node"), "--config",
                     spec.node_config.string(), "--lcm-url", spec.lcm_url},
                    run.node_out, run.dir / "node.err");
  if (!wait_until([&] {
        return !node.running() ||
               (udp_sockets_on_port(port) > udp_recorders && can_receivers("vcan0") > can_recorders);
      }, kBindGuardMs) || !node.running()) {
    run.node_exit = node.wait(kStopGuardMs);
    run.error = "wtim-node did not bind to vcan0 and LCM (exit " + std::to_string(run.node_exit) + ", see node.err)";
    return run;
  }

  std::vector<std::string> plant_argv = {binary("wtim-plant"), "--config", spec.plant_config.string(),
                                         "--interface", "vcan0", "--duration", std::to_string(spec.duration_s),
                                         "--lcm-url", spec.lcm_url, "--truth-csv", run.truth_csv.string()};
  plant_argv.insert(plant_argv.end(), spec.plant_flags.begin(), spec.plant_flags.end());
  ChildProcess plant(plant_argv, run.plant_out, run.dir / "plant.err");
  std::thread during;
  if (spec.during) during = std::thread(spec.during);
  run.plant_exit =
      plant.wait(static_cast<int>(spec.duration_s * 1000.0 * kPlantEndGuardFactor) + kPlantEndGuardExtraMs);
  if (during.joinable()) during.join();

  node.signal(SIGINT);
  run.node_exit = node.wait(kStopGuardMs);
  logger.signal(SIGINT);
  candump.signal(SIGINT);
  logger.wait(kStopGuardMs);
  candump.wait(kStopGuardMs);
  if (run.plant_exit != 0) run.error = "wtim-plant exited " + std::to_string(run.plant_exit) + " (see plant.err)";
  if (run.node_exit != 0) run.error += " wtim-node exited " + std::to_string(run.node_exit) + " (see node.err)";
  return run;
}

}  // namespace wtim::hil
