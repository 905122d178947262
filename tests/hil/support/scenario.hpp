// One HIL scenario run on vcan0: wtim-node and wtim-plant as separate
// processes, with the real lcm-logger recording every LCM message and the
// real candump -L recording the bus, all in the run's artefact folder.
//
// Order: logger and candump first (both bound before anything is sent), then
// the node (bound to vcan0 before the plant starts; under the LD_PRELOAD
// malloc probe that counts its CAN reader thread's allocations), then the plant for its
// --duration; when the plant has ended the node gets SIGINT (it flushes its
// last health message), then the recorders do.  Every wait is a hang guard
// in host wall-clock time, never a criterion.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace wtim::hil {

struct ScenarioSpec {
  std::string name;                      ///< artefact subfolder, e.g. "convergence"
  std::filesystem::path node_config;     ///< wtim-node --config
  std::filesystem::path plant_config;    ///< wtim-plant --config
  double duration_s = 60.0;              ///< [s] the plant's --duration: the scenario's bus time
  std::vector<std::string> plant_flags;  ///< faults etc., e.g. {"--loss-pct", "20"}
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  /// Run on a thread of its own once the plant has started, joined after
  /// it ends: what a scenario does to the running node (a command, ...).
  std::function<void()> during;
};

struct ScenarioRun {
  std::filesystem::path dir;  ///< artefact folder of this scenario
  std::filesystem::path lcm_log, candump_log, truth_csv, node_out, plant_out;
  std::filesystem::path alloc_probe_json;  ///< the node's reader-thread allocations (thread_alloc_probe.cpp)
  int node_exit = -1;
  int plant_exit = -1;
  std::string error;  ///< why the run itself failed (a tool did not start, bind or end); empty if it ran
  bool ok() const { return error.empty(); }
};

/// Runs the scenario; see above.  Binaries from WTIM_BINARY_DIR/bin.
ScenarioRun run_scenario(const ScenarioSpec& spec);

}  // namespace wtim::hil
