// wtim-vehicle: the paper's Section 4.3 vehicle simulations (issue 7).
//
//   wtim-vehicle --scenario ugv8|rover4-slope|rover4-hil --duration S --out DIR
//
// writes DIR/trajectory.csv, DIR/wheel_forces.csv, DIR/summary.txt,
// DIR/summary.json (stalled, stall_slope_deg, final_distance_m), DIR/model.xml (the MJCF as loaded) and DIR/*.png (python3-matplotlib).
// A scenario with a [hil] table (rover4-hil) also writes what the rover's
// drives and sensors would send the onboard node: DIR/bus.log (candump -L)
// and DIR/inputs.lcmlog (LCM log), for `wtim-node --replay`.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include "wtim/io/provenance.h"
#include "wtim/vehicle/progress_monitor.h"
#include "wtim/vehicle/run_outputs.h"
#include "wtim/vehicle/simulation.h"
#ifdef WTIM_VEHICLE_HIL
#include "wtim/vehicle/hil_logs.h"
#endif

namespace {

bool driving(const wtim::vehicle::Simulation& sim) {
  for (int i = 0; i < sim.num_wheels(); ++i) {
    if (sim.wheel_command_rad_s(i) != 0.0) return true;
  }
  return false;
}

/// summary.json: the outcome as numbers, for scripts (the Python package's
/// mobility Monte Carlo); summary.txt says the same in prose.
nlohmann::json summary_json(const wtim::vehicle::Simulation& sim, const wtim::vehicle::VehicleSpec& spec,
                            const wtim::vehicle::ProgressMonitor& progress, const std::string& scenario,
                            const std::string& config) {
  // A climb stalls where it got furthest, whatever it slid back after.
  const double stall_slope_deg = spec.terrain.slope_deg_at(progress.stall_x_m());
  nlohmann::json j = {{"scenario", scenario},
                      {"simulated_s", sim.time_s()},
                      {"stalled", progress.stalled()},
                      {"stall_time_s", progress.stalled() ? nlohmann::json(progress.stall_time_s()) : nlohmann::json(nullptr)},
                      {"stall_slope_deg", progress.stalled() ? nlohmann::json(stall_slope_deg) : nlohmann::json(nullptr)},
                      {"final_distance_m", progress.distance_m()},
                      {"max_distance_m", progress.max_distance_m()},
                      {"final_x_m", progress.x_m()},
                      {"ground_slope_deg_at_end", spec.terrain.slope_deg_at(progress.x_m())}};
  j["provenance"] = wtim::provenance_json({config, {}, std::nullopt});
  return j;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

#ifdef WTIM_VEHICLE_HIL
const std::vector<std::string> kScenarios{"ugv8", "rover4-slope", "rover4-hil"};
#else
const std::vector<std::string> kScenarios{"ugv8", "rover4-slope"};
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"WTIM at every wheel of a MuJoCo vehicle (paper Section 4.3)"};
  app.set_version_flag("--version", wtim::version_string());
  std::string scenario = "ugv8", out_dir, config;
  double duration_s = 20.0, log_interval_s = 0.01;
  bool no_plots = false;
  app.add_option("--scenario", scenario, "ugv8 | rover4-slope | rover4-hil")->check(CLI::IsMember(kScenarios));
  app.add_option("--duration", duration_s, "simulated time [s]")->check(CLI::PositiveNumber);
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--config", config, "scenario TOML (default: data/vehicle/<scenario>.toml)");
  app.add_option("--log-interval", log_interval_s, "CSV sample interval [s]")->check(CLI::PositiveNumber);
  app.add_flag("--no-plots", no_plots, "write the CSV only");
  CLI11_PARSE(app, argc, argv);
  if (config.empty()) config = std::string(WTIM_VEHICLE_DATA_DIR) + "/" + scenario + ".toml";

  try {
    const wtim::vehicle::VehicleSpec spec = wtim::vehicle::load_vehicle_spec(config);
    wtim::vehicle::Simulation sim(spec);
    std::filesystem::create_directories(out_dir);
    std::ofstream(out_dir + "/model.xml") << sim.mjcf();
    wtim::vehicle::RunCsv csv(out_dir);
    const double dt = spec.timestep_s;
#ifdef WTIM_VEHICLE_HIL
    std::unique_ptr<wtim::vehicle::HilLogs> hil;
    if (spec.hil.enabled) {
      hil = std::make_unique<wtim::vehicle::HilLogs>(spec, out_dir + "/bus.log", out_dir + "/inputs.lcmlog");
    }
#else
    if (spec.hil.enabled) throw std::runtime_error("[hil] needs the onboard node (LCM), which this build lacks");
#endif
    const long steps = std::lround(duration_s / dt);
    const long every = std::max(1L, std::lround(log_interval_s / dt));
    sim.set_timing(true);
    wtim::vehicle::ProgressMonitor progress;
    const auto wall0 = std::chrono::steady_clock::now();
    for (long k = 1; k <= steps; ++k) {
      sim.step();
      const wtim::vehicle::ChassisState c = sim.chassis();
      progress.record(sim.time_s(), c.position_m, c.R_0c.col(0), driving(sim));
#ifdef WTIM_VEHICLE_HIL
      if (hil) hil->record(sim);
#endif
      if (k % every == 0) csv.write(sim, spec);
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

    std::ostringstream hil_text;
#ifdef WTIM_VEHICLE_HIL
    if (hil) {
      const wtim::vehicle::HilLogCounts n = hil->counts();
      hil_text << "hil: " << n.frames_written << " CAN frames in bus.log (" << n.frames_refused << " refused), "
               << n.lcm_events << " LCM events in inputs.lcmlog (" << n.lcm_failures << " failed), clock "
               << std::setprecision(12) << spec.hil.epoch_s << " s + simulated time\n";
      if (n.frames_refused != 0 || n.lcm_failures != 0) throw std::runtime_error("the HIL logs are incomplete");
    }
#endif
    const std::string summary = wtim::vehicle::run_summary(sim, spec, {scenario, config, wall_s}, hil_text.str());
    std::ofstream(out_dir + "/summary.txt") << summary;
    std::ofstream(out_dir + "/summary.json") << summary_json(sim, spec, progress, scenario, config).dump(2) << "\n";
    std::cout << summary;
    csv.close();

    if (!no_plots) {
      const std::string cmd = shell_quote(WTIM_VEHICLE_PYTHON) + " " + shell_quote(WTIM_VEHICLE_PLOT_SCRIPT) + " " + shell_quote(out_dir) +
                              " " + shell_quote(scenario);
      if (std::system(cmd.c_str()) != 0) {
        std::cerr << "wtim-vehicle: plotting failed (needs python3-matplotlib); the CSV files are written\n";
        return 3;
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "wtim-vehicle: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
