#include "wtim/vehicle/run_outputs.h"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "wtim/constants.h"
#include "wtim/status.h"
#include "wtim/vehicle/drawbar_pull.h"

namespace wtim::vehicle {

RunCsv::RunCsv(const std::string& out_dir)
    : trajectory_(out_dir + "/trajectory.csv"), wheels_(out_dir + "/wheel_forces.csv") {
  trajectory_ << std::setprecision(9)
              << "t_s,x_m,y_m,z_m,yaw_deg,pitch_deg,roll_deg,forward_speed_m_s,yaw_rate_rad_s,ground_slope_deg,"
                 "mean_slip,cmd_left_rad_s,cmd_right_rad_s\n";
  wheels_ << std::setprecision(9)
          << "t_s,wheel,soil_class,Fx2_N,Fy2_N,Fz2_N,Mx2_Nm,My2_Nm,Mz2_Nm,damper_N,slip,sinkage_m,"
             "wheel_speed_rad_s,motor_torque_Nm,status,events\n";
}

void RunCsv::write(const Simulation& sim, const VehicleSpec& spec) {
  const ChassisState c = sim.chassis();
  double slip_sum = 0;
  for (int i = 0; i < sim.num_wheels(); ++i) slip_sum += sim.wheel(i).model.slip;
  const double t = sim.time_s();
  trajectory_ << t << ',' << c.position_m.x() << ',' << c.position_m.y() << ',' << c.position_m.z() << ','
              << c.yaw_rad * kRadToDeg << ',' << c.pitch_rad * kRadToDeg << ',' << c.roll_rad * kRadToDeg << ','
              << c.forward_speed_m_s() << ',' << c.yaw_rate_rad_s() << ','
              << spec.terrain.slope_deg_at(c.position_m.x()) << ',' << slip_sum / sim.num_wheels() << ','
              << spec.drive.left_at(t) << ',' << spec.drive.right_at(t) << '\n';
  for (int i = 0; i < sim.num_wheels(); ++i) {
    const WheelResult& w = sim.wheel(i);
    const auto& f = w.model.wrench.force_N;
    const auto& m = w.model.wrench.moment_Nm;
    wheels_ << t << ',' << spec.wheels[static_cast<std::size_t>(i)].name << ',' << int(w.soil_class) << ','
            << f.x() << ',' << f.y() << ',' << f.z() << ',' << m.x() << ',' << m.y() << ',' << m.z() << ','
            << w.damper_N << ',' << w.model.slip << ',' << w.model.sinkage_m << ',' << sim.wheel_speed_rad_s(i)
            << ',' << sim.motor_torque_Nm(i) << ',' << status_name(w.status.code) << ',' << w.events << '\n';
  }
}

void RunCsv::close() {
  trajectory_.close();
  wheels_.close();
}

double wheel_hop_rad_s(const SoilClass& soil, const VehicleSpec& spec) {
  return std::sqrt(soil.normal_stiffness_N_m * spec.gravity_m_s2 / spec.static_wheel_load_N());
}

std::string run_summary(const Simulation& sim, const VehicleSpec& spec, const RunFacts& facts,
                        const std::string& extra) {
  std::ostringstream sum;
  sum << std::setprecision(6);
  const SoilClass& soil = sim.soils()[0];
  sum << "scenario " << facts.scenario << " (" << facts.config << ")\n"
      << "simulated " << sim.time_s() << " s in " << facts.wall_s << " s wall (with CSV): real-time factor "
      << sim.time_s() / facts.wall_s << ", WTIM share " << 100 * sim.wtim_wall_time_s() / facts.wall_s << " %\n"
      << "mass " << spec.total_mass_kg() << " kg, static wheel load " << spec.static_wheel_load_N()
      << " N, static sinkage " << soil.static_sinkage_m * 1e3 << " mm, soil stiffness " << soil.normal_stiffness_N_m
      << " N/m, damper " << soil.normal_damping_N_s_m << " N s/m, wheel-hop " << wheel_hop_rad_s(soil, spec)
      << " rad/s\n";
  const ChassisState c = sim.chassis();
  sum << "final x " << c.position_m.x() << " m, y " << c.position_m.y() << " m, yaw " << c.yaw_rad * kRadToDeg
      << " deg, forward speed " << c.forward_speed_m_s() << " m/s, yaw rate " << c.yaw_rate_rad_s() << " rad/s\n";
  if (std::abs(c.yaw_rate_rad_s()) > 1e-6) {
    sum << "turning radius |v / yaw rate| " << std::abs(c.forward_speed_m_s() / c.yaw_rate_rad_s()) << " m\n";
  }
  if (facts.scenario == "rover4-slope") {
    const SlopePrediction p = predict_max_slope(soil.params, soil.options, spec.static_wheel_load_N());
    sum << "ground slope under the rover at the end " << spec.terrain.slope_deg_at(c.position_m.x())
        << " deg; single-wheel prediction atan(max DP/W) " << p.slope_rad * kRadToDeg << " deg (max DP/W "
        << p.max_dp_over_w << " at slip " << p.slip_at_max << ", load " << p.normal_load_N << " N)\n";
  }
  sum << extra;
  sum << "engine (chassis) contacts at the end: " << sim.engine_contacts() << "\n";
  sum << "wheel events (steps):\n";
  for (int i = 0; i < sim.num_wheels(); ++i) {
    sum << "  " << spec.wheels[static_cast<std::size_t>(i)].name << ':';
    for (int e = 0; e < kNumWheelEvents; ++e) {
      sum << ' ' << wheel_event_name(static_cast<WheelEvent>(e)) << '=' << sim.event_count(i, static_cast<WheelEvent>(e));
    }
    sum << '\n';
  }
  return sum.str();
}

}  // namespace wtim::vehicle
