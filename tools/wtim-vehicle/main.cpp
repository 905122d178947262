// wtim-vehicle: the paper's Section 4.3 vehicle simulations (issue 7).
//
//   wtim-vehicle --scenario ugv8|rover4-slope|rover4-hil --duration S --out DIR
//
// writes DIR/trajectory.csv, DIR/wheel_forces.csv, DIR/summary.txt,
// DIR/model.xml (the MJCF as loaded) and DIR/*.png (python3-matplotlib).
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

#include "wtim/io/provenance.h"
#include "wtim/constants.h"
#include "wtim/vehicle/drawbar_pull.h"
#include "wtim/vehicle/simulation.h"
#ifdef WTIM_VEHICLE_HIL
#include "wtim/vehicle/hil_logs.h"
#endif

namespace {

using wtim::kRadToDeg;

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
    std::ofstream traj(out_dir + "/trajectory.csv");
    std::ofstream wheels(out_dir + "/wheel_forces.csv");
    traj << std::setprecision(9)
         << "t_s,x_m,y_m,z_m,yaw_deg,pitch_deg,roll_deg,forward_speed_m_s,yaw_rate_rad_s,ground_slope_deg,"
            "mean_slip,cmd_left_rad_s,cmd_right_rad_s\n";
    wheels << std::setprecision(9)
           << "t_s,wheel,soil_class,Fx2_N,Fy2_N,Fz2_N,Mx2_Nm,My2_Nm,Mz2_Nm,damper_N,slip,sinkage_m,"
              "wheel_speed_rad_s,motor_torque_Nm,status,events\n";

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
    const auto wall0 = std::chrono::steady_clock::now();
    for (long k = 1; k <= steps; ++k) {
      sim.step();
#ifdef WTIM_VEHICLE_HIL
      if (hil) hil->record(sim);
#endif
      if (k % every != 0) continue;
      const wtim::vehicle::ChassisState c = sim.chassis();
      double slip_sum = 0;
      for (int i = 0; i < sim.num_wheels(); ++i) slip_sum += sim.wheel(i).model.slip;
      const double t = sim.time_s();
      traj << t << ',' << c.position_m.x() << ',' << c.position_m.y() << ',' << c.position_m.z() << ','
           << c.yaw_rad * kRadToDeg << ',' << c.pitch_rad * kRadToDeg << ',' << c.roll_rad * kRadToDeg << ','
           << c.forward_speed_m_s() << ',' << c.yaw_rate_rad_s() << ','
           << spec.terrain.slope_deg_at(c.position_m.x()) << ',' << slip_sum / sim.num_wheels() << ','
           << spec.drive.left_at(t) << ',' << spec.drive.right_at(t) << '\n';
      for (int i = 0; i < sim.num_wheels(); ++i) {
        const wtim::vehicle::WheelResult& w = sim.wheel(i);
        const auto& f = w.model.wrench.force_N;
        const auto& m = w.model.wrench.moment_Nm;
        wheels << t << ',' << spec.wheels[static_cast<std::size_t>(i)].name << ',' << int(w.soil_class) << ','
               << f.x() << ',' << f.y() << ',' << f.z() << ',' << m.x() << ',' << m.y() << ',' << m.z() << ','
               << w.damper_N << ',' << w.model.slip << ',' << w.model.sinkage_m << ',' << sim.wheel_speed_rad_s(i)
               << ',' << sim.motor_torque_Nm(i) << ',' << wtim::status_name(w.status.code) << ',' << w.events
               << '\n';
      }
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

    std::ostringstream sum;
    sum << std::setprecision(6);
    const wtim::vehicle::SoilClass& soil = sim.soils()[0];
    sum << "scenario " << scenario << " (" << config << ")\n"
        << "simulated " << sim.time_s() << " s in " << wall_s << " s wall (with CSV): real-time factor "
        << sim.time_s() / wall_s << ", WTIM share " << 100 * sim.wtim_wall_time_s() / wall_s << " %\n"
        << "mass " << spec.total_mass_kg() << " kg, static wheel load " << spec.static_wheel_load_N()
        << " N, static sinkage " << soil.static_sinkage_m * 1e3 << " mm, soil stiffness "
        << soil.normal_stiffness_N_m << " N/m, damper " << soil.normal_damping_N_s_m << " N s/m, wheel-hop "
        << std::sqrt(soil.normal_stiffness_N_m * spec.gravity_m_s2 / spec.static_wheel_load_N()) << " rad/s\n";
    const wtim::vehicle::ChassisState c = sim.chassis();
    sum << "final x " << c.position_m.x() << " m, y " << c.position_m.y() << " m, yaw " << c.yaw_rad * kRadToDeg
        << " deg, forward speed " << c.forward_speed_m_s() << " m/s, yaw rate " << c.yaw_rate_rad_s() << " rad/s\n";
    if (std::abs(c.yaw_rate_rad_s()) > 1e-6) {
      sum << "turning radius |v / yaw rate| " << std::abs(c.forward_speed_m_s() / c.yaw_rate_rad_s()) << " m\n";
    }
    if (scenario == "rover4-slope") {
      const wtim::vehicle::SlopePrediction p =
          wtim::vehicle::predict_max_slope(soil.params, soil.options, spec.static_wheel_load_N());
      sum << "ground slope under the rover at the end " << spec.terrain.slope_deg_at(c.position_m.x())
          << " deg; single-wheel prediction atan(max DP/W) " << p.slope_rad * kRadToDeg << " deg (max DP/W "
          << p.max_dp_over_w << " at slip " << p.slip_at_max << ", load " << p.normal_load_N << " N)\n";
    }
#ifdef WTIM_VEHICLE_HIL
    if (hil) {
      const wtim::vehicle::HilLogCounts n = hil->counts();
      sum << "hil: " << n.frames_written << " CAN frames in bus.log (" << n.frames_refused << " refused), "
          << n.lcm_events << " LCM events in inputs.lcmlog (" << n.lcm_failures << " failed), clock "
          << std::setprecision(12) << spec.hil.epoch_s << std::setprecision(6) << " s + simulated time\n";
      if (n.frames_refused != 0 || n.lcm_failures != 0) throw std::runtime_error("the HIL logs are incomplete");
    }
#endif
    sum << "engine (chassis) contacts at the end: " << sim.engine_contacts() << "\n";
    sum << "wheel events (steps):\n";
    for (int i = 0; i < sim.num_wheels(); ++i) {
      sum << "  " << spec.wheels[static_cast<std::size_t>(i)].name << ':';
      for (int e = 0; e < wtim::vehicle::kNumWheelEvents; ++e) {
        sum << ' ' << wtim::vehicle::wheel_event_name(static_cast<wtim::vehicle::WheelEvent>(e)) << '='
            << sim.event_count(i, static_cast<wtim::vehicle::WheelEvent>(e));
      }
      sum << '\n';
    }
    std::ofstream(out_dir + "/summary.txt") << sum.str();
    std::cout << sum.str();
    traj.close();
    wheels.close();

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
