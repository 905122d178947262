// wtim-plant: the simulated ODrive plant on a CAN interface, for HIL tests.
// Exit codes: 0 done, 2 a bad flag value or a resource that cannot be opened
// (CAN interface, LCM URL, files), 3 a config error.
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "wtim/io/provenance.h"
#include "bus_sink.h"
#include "run_loop.h"
#include "summary.h"
#include "wtim/drivers/can_socket.hpp"

namespace {

using namespace wtim;

constexpr int kExitResource = 2;
constexpr int kExitConfig = 3;

struct Options {
  std::string config, interface_name, log_path, lcm_url, truth_csv;
  bool no_lcm = false, lifted = false;
  plant::FaultConfig faults;
  plant_tool::RunOptions run;
};

void add_fault_flags(CLI::App& app, plant::FaultConfig& f) {
  app.add_option("--loss-pct", f.loss_pct, "frames lost independently [%]")->group("Faults");
  app.add_option("--burst-pct", f.burst_pct, "chance per frame that a loss burst starts [%]")->group("Faults");
  app.add_option("--burst-frames", f.burst_frames, "frames lost in one burst")->group("Faults");
  app.add_option("--delay-ms", f.delay_ms, "delay of every frame [ms]")->group("Faults");
  app.add_option("--jitter-ms", f.jitter_ms, "plus a uniform [0, jitter) per frame [ms]; frames may reorder")
      ->group("Faults");
  app.add_option("--stall-at", f.stall_at_s, "bus stall start [s since the start]; frames held until its end")
      ->group("Faults");
  app.add_option("--stall-ms", f.stall_ms, "bus stall length [ms]")->group("Faults");
  app.add_option("--corrupt-pct", f.corrupt_pct, "frames corrupted: wrong DLC or a NaN float [%]")->group("Faults");
  app.add_option("--flood-load", f.flood_load, "foreign ids at this fraction of --bitrate [0..1]")->group("Faults");
  app.add_option("--bitrate", f.bitrate_bps, "bitrate the flood load refers to [bit/s]")->group("Faults");
  app.add_option("--fault-seed", f.seed, "seed of the fault injector")->group("Faults");
  // Windows [s since the start]: by default each fault acts all along.
  app.add_option("--loss-from", f.loss_from_s, "loss and bursts from this time [s]")->group("Fault windows");
  app.add_option("--loss-until", f.loss_until_s, "... until this time [s]")->group("Fault windows");
  app.add_option("--corrupt-from", f.corrupt_from_s, "corruption from this time [s]")->group("Fault windows");
  app.add_option("--corrupt-until", f.corrupt_until_s, "... until this time [s]")->group("Fault windows");
  app.add_option("--flood-from", f.flood_from_s, "the flood from this time [s]")->group("Fault windows");
  app.add_option("--flood-until", f.flood_until_s, "... until this time [s]")->group("Fault windows");
}

/// The flag of a FaultConfig field, for error messages.
std::string flag_of(const std::string& field) {
  if (field == "bitrate_bps") return "--bitrate";
  std::string flag = "--" + field;
  if (flag.size() > 2 && flag.compare(flag.size() - 2, 2, "_s") == 0) flag.resize(flag.size() - 2);  // --stall-at
  for (char& c : flag) c = c == '_' ? '-' : c;
  return flag;
}

int fail(int code, const std::string& message) {
  std::cerr << "wtim-plant: " << message << "\n";
  return code;
}

/// A plant node inside the flood's id range would be flooded with its own ids.
std::optional<std::string> flood_overlap(const plant::PlantConfig& c, const plant::FaultConfig& f) {
  if (f.flood_load <= 0.0) return std::nullopt;
  for (const plant::PlantWheel& w : c.wheels) {
    const std::uint32_t first = static_cast<std::uint32_t>(w.node_id) << drivers::odrive::kCommandBits;
    const std::uint32_t last = first | drivers::odrive::kCommandMask;
    if (first <= f.flood_id_max && last >= f.flood_id_min) {
      return "--flood-load: the flood's ids " + std::to_string(f.flood_id_min) + ".." + std::to_string(f.flood_id_max) +
             " include those of node " + std::to_string(w.node_id) + "; give the plant's wheels lower node ids";
    }
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wtim-plant: simulated ODrive CAN Simple wheels on a truth soil, for HIL tests (issue 5).\n"
      "Sends encoder estimates, Iq and heartbeats on --interface in real time, answers RTR requests,\n"
      "follows Set_Input_Vel when --lifted, publishes ground speed (and drawbar pull, sinkage) on LCM,\n"
      "writes the truth to --truth-csv, and prints a JSON counter summary at exit (SIGINT/SIGTERM clean)."};
  app.set_version_flag("--version", wtim::version_string());
  Options o;
  app.add_option("--config", o.config, "wtim config with a [plant] table (data/plant/*.toml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--interface", o.interface_name, "CAN interface, e.g. vcan0 (none: --log only)");
  app.add_option("--log", o.log_path, "also write the frames sent as a candump -L log");
  app.add_option("--duration", o.run.duration_s, "stop after this many seconds (0: at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lcm-url", o.lcm_url, "LCM URL (default: LCM's own, udpm://239.255.76.67:7667)");
  app.add_flag("--no-lcm", o.no_lcm, "do not publish the robot inputs");
  app.add_option("--inputs-hz", o.run.inputs_hz, "LCM rate of the robot inputs [Hz]")->check(CLI::PositiveNumber);
  app.add_option("--truth-csv", o.truth_csv, "write the truth here (time, wheel, phase, slip, torque, soil, ...)");
  app.add_option("--truth-hz", o.run.truth_hz, "truth rows per wheel per second")->check(CLI::PositiveNumber);
  app.add_flag("--lifted", o.lifted, "wheels in the air: no soil, follow Set_Input_Vel (drivetrain calibration)");
  app.add_option("--reboot-at", o.run.reboot_at_s, "reboot a controller at this time [s since the start]")
      ->group("Faults");
  app.add_option("--reboot-wheel", o.run.reboot_wheel, "which wheel (position in the config) reboots")->group("Faults");
  app.add_option("--reboot-ms", o.run.reboot_ms, "how long the rebooting controller is silent [ms]")
      ->check(CLI::NonNegativeNumber)
      ->group("Faults");
  std::optional<double> contact_period_s;
  app.add_option("--contact-period", contact_period_s,
                 "solve each wheel's soil contact at most this often [s], holding it in between (the config's "
                 "plant.contact_period_s; for emulated HIL runs)")
      ->check(CLI::NonNegativeNumber);
  add_fault_flags(app, o.faults);
  CLI11_PARSE(app, argc, argv);

  plant::PlantConfig config;
  try {
    config = plant::load_plant_config(o.config);
    if (contact_period_s) config.contact_period_s = *contact_period_s;
  } catch (const ConfigError& e) {
    return fail(kExitConfig, e.what());
  }
  plant::WheelPlant plant;
  std::string error;
  if (!plant.init(config, &error)) return fail(kExitConfig, o.config + ": " + error);
  plant.set_lifted(o.lifted);
  plant::FaultError fault_error;
  if (!plant::validate(o.faults, &fault_error)) {
    return fail(kExitResource,
                flag_of(fault_error.field) + " = " + std::to_string(fault_error.value) + ": " + fault_error.reason);
  }
  if (const auto overlap = flood_overlap(config, o.faults)) return fail(kExitResource, *overlap);
  if (o.run.reboot_at_s >= 0.0 && o.run.reboot_wheel >= plant.num_wheels()) {
    return fail(kExitResource, "--reboot-wheel = " + std::to_string(o.run.reboot_wheel) + ": the config has " +
                                   std::to_string(plant.num_wheels()) + " wheel(s)");
  }
  if (o.interface_name.empty() && o.log_path.empty()) {
    return fail(kExitResource, "give --interface (e.g. vcan0) or --log FILE: the frames need somewhere to go");
  }

  std::optional<drivers::CanSocket> socket;
  if (!o.interface_name.empty()) {
    drivers::CanSocketOptions so;
    so.interface_name = o.interface_name;
    so.enable_fd = false;  // ODrive CAN Simple is classic CAN
    drivers::CanOpenError open_error;
    socket = drivers::CanSocket::open(so, open_error);
    if (!socket) return fail(kExitResource, "--interface: " + open_error.message());
  }
  std::unique_ptr<lcm::LCM> lcm;
  if (!o.no_lcm) {
    lcm = std::make_unique<lcm::LCM>(o.lcm_url);
    if (!lcm->good()) {
      return fail(kExitResource, "--lcm-url: LCM cannot open '" + (o.lcm_url.empty() ? "(default)" : o.lcm_url) +
                                     "'. For udpm it needs a multicast route, e.g. `ip route add 224.0.0.0/4 dev lo`"
                                     " (or give --no-lcm)");
    }
  }
  std::ofstream log_file, truth_file;
  if (!o.log_path.empty()) {
    log_file.open(o.log_path);
    if (!log_file) return fail(kExitResource, "--log: cannot write '" + o.log_path + "'");
  }
  if (!o.truth_csv.empty()) {
    truth_file.open(o.truth_csv);
    if (!truth_file) return fail(kExitResource, "--truth-csv: cannot write '" + o.truth_csv + "'");
  }

  drivers::FdTransport* can = socket ? &socket->transport() : nullptr;
  plant_tool::BusSink bus(can, o.log_path.empty() ? nullptr : &log_file,
                          o.interface_name.empty() ? "vcan0" : o.interface_name);
  plant::FaultInjector injector(o.faults, bus);
  plant_tool::PublishCounters published;
  const plant_tool::RunResult result =
      plant_tool::run(plant, injector, can, lcm.get(), o.truth_csv.empty() ? nullptr : &truth_file, o.run, &published);
  std::cout << plant_tool::summary(plant, injector, bus, can, published, result).dump(2) << "\n";
  return 0;
}
