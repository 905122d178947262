// wtim-node: CAN -> decoder -> wheel sample -> online estimator -> LCM.
//   wtim-node --sim --duration 30            the built-in simulated rover
//   wtim-node --config robot.toml            on the robot's CAN interface
//   wtim-node --config robot.toml --replay bus.log --replay-lcm inputs.lcmlog
//   wtim-node --sim --calibrate-drivetrain   (wheels lifted!)
//   wtim-node --check-config robot.toml      validate a config without a bus
//   wtim-node --config robot.toml --probe 5  what is on the bus, and what the config misses
// See --help and node/README.md.
#include <memory>
#include <csignal>
#include <iostream>

#include <CLI/CLI.hpp>

#include "wtim/io/provenance.h"
#include "wtim/sim/sim_can_source.h"
#include "wtim/config/config_reader.h"
#include "wtim/estimator/solver_logging.h"
#include "wtim/node/bus_probe.h"
#include "wtim/node/can_source.h"
#include "wtim/node/drivetrain_calibration.h"
#include "wtim/node/node.h"
#include "wtim/node/node_config.h"
#include "wtim/node/replay.h"

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) { g_stop = true; }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  wtim::estimator::init_solver_logging(argv[0]);
  CLI::App app{
      "wtim-node: the onboard soil estimator.  Reads motor telemetry from SocketCAN (ODrive CAN Simple or "
      "CANopen CiA 402), the robot's ground speed and optional loads, drawbar pull and sinkage from LCM, fits "
      "the soil online, and publishes WTIM_WHEEL_STATE, WTIM_SOIL_ESTIMATE, WTIM_TRACTION_FF and WTIM_HEALTH "
      "on LCM.  SIGINT/SIGTERM stop it cleanly."};
  app.set_version_flag("--version", wtim::version_string());
  std::string config_path;
  std::string check_path;
  wtim::node::RunOptions options;
  app.add_option("--check-config", check_path,
                 "validate this node config and print what it sets up, per wheel; opens no bus (exit 0, or 3 "
                 "naming the bad key)");
  bool sim = false, quiet = false;
  app.add_option("--config", config_path,
                 "node config (TOML: model, [node], [can], [drivetrain], [wheels], ...); default with --sim: " +
                     wtim::node::default_sim_config_path())
      ->check(CLI::ExistingFile);
  app.add_flag("--sim", sim,
               "replace the CAN bus by the built-in plant (plant/: simulated ODrive wheels on the soil of the "
               "config's [sim] plant) over an in-process socketpair");
  app.add_option("--duration", options.duration_s, "stop after this many seconds [s]; 0 runs until SIGINT")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lcm-url", options.lcm_url,
                 "LCM provider URL; default [node] lcm_url, else udpm://239.255.76.67:7667?ttl=0");
  app.add_flag("--quiet", quiet, "do not print each soil estimate");
  app.add_option("--estimates-csv", options.estimates_csv,
                 "write every published soil estimate to this CSV (time_s, c, phi, K with their std, class, flags)");
  wtim::node::ReplayOptions replay;
  auto* replay_opt = app.add_option("--replay", replay.can_log,
                                    "replay a candump -L log of the CAN bus instead of reading CAN (time-aligned, "
                                    "through the same decoders and estimator)")
                         ->check(CLI::ExistingFile);
  app.add_option("--replay-lcm", replay.lcm_log,
                 "with --replay: an lcm-logger file of the non-CAN inputs (WTIM_GROUND_SPEED, WTIM_WHEEL_LOAD, ...)")
      ->check(CLI::ExistingFile)
      ->needs(replay_opt);
  app.add_option("--replay-speed", replay.speed, "with --replay: 1 = recorded speed, 0 = as fast as possible")
      ->check(CLI::NonNegativeNumber)
      ->needs(replay_opt);
  app.add_option("--replay-max-gap", replay.max_gap_s,
                 "with --replay: a jump of log time beyond this many seconds is reported with its line and not slept "
                 "through")
      ->check(CLI::PositiveNumber)
      ->needs(replay_opt);
  app.add_option("--replay-min-usable", replay.min_usable,
                 "with --replay: exit 4 when fewer than this fraction of the frames are usable (log time running "
                 "backwards)")
      ->check(CLI::Range(0.0, 1.0))
      ->needs(replay_opt);
  bool calibrate = false;
  wtim::node::CalibrationOptions calibration;
  auto* calibrate_opt = app.add_flag(
      "--calibrate-drivetrain", calibrate,
      "WHEELS LIFTED: spin every wheel at --calibration-speeds, fit the drivetrain loss T_c sgn(w) + b_v w from "
      "the current, and print the [effects.drivetrain_friction] table for the config");
  app.add_option("--calibration-speeds", calibration.wheel_speeds_rad_s, "wheel speeds of the sweep [rad/s]")
      ->needs(calibrate_opt)
      ->delimiter(',');
  app.add_flag("--yes", calibration.confirmed,
               "with --calibrate-drivetrain on a robot: start without asking (it prints what it will command and "
               "waits for 'yes' otherwise)")
      ->needs(calibrate_opt);
  replay_opt->excludes(calibrate_opt);
  double probe_s = 0.0;
  auto* probe_opt = app.add_option("--probe", probe_s,
                                   "listen to the bus for this many seconds, send nothing, and print JSON: the node "
                                   "ids and message types seen with their rates, what the config needs and what is "
                                   "missing, the bus state and error counters (exit 0, or 6 when something is missing)")
                        ->check(CLI::PositiveNumber);
  probe_opt->excludes(replay_opt)->excludes(calibrate_opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (!check_path.empty()) {
    try {
      wtim::node::describe(wtim::node::load_node_config(check_path), std::cout);
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "wtim-node: " << e.what() << "\n";
      return 3;
    }
  }
  if (config_path.empty()) {
    if (!sim) {
      std::cerr << "wtim-node: --config FILE is required unless --sim is given (see --help)\n";
      return 2;
    }
    config_path = wtim::node::default_sim_config_path();
  }
  wtim::node::NodeConfig config;
  try {
    config = wtim::node::load_node_config(config_path);
  } catch (const std::exception& e) {
    std::cerr << "wtim-node: " << e.what() << "\n";
    return 3;
  }
  options.print_estimates = !quiet;
  options.stop = &g_stop;
  install_signal_handlers();
  wtim::node::RunSummary summary;
  int code = 1;
  try {  // an unexpected error is a runtime failure that names itself, never an abort
    if (!replay.can_log.empty()) {
      code = wtim::node::run_replay(config, replay, options, std::cout, std::cerr, &summary);
    } else {
      // The bus: the config's interface, or with --sim the simulator (wtim::sim).
      const std::unique_ptr<wtim::node::CanSource> can =
          sim ? wtim::sim::open_sim(config_path, std::cerr) : wtim::node::open_socket_can(config, std::cerr);
      if (!can) return 1;
      if (probe_s > 0.0) return wtim::node::run_probe(config, probe_s, *can, std::cout, &g_stop);
      if (calibrate) {
        calibration.stop = &g_stop;
        return wtim::node::run_calibration(config, calibration, *can, std::cin, std::cout, std::cerr);
      }
      code = wtim::node::run_node(config, options, *can, std::cout, std::cerr, &summary);
    }
  } catch (const std::exception& e) {
    std::cerr << "wtim-node: " << e.what() << "\n";
    return 1;
  }
  // Every run that got going says what it did, a failed replay too.
  if (code == 0 || code == wtim::node::kReplayMostlyUnusable || code == wtim::node::kReplaySkippedInput) {
    wtim::node::print_summary(summary, std::cout);
  }
  return code;
}
