// The multibody vehicle in MuJoCo with a WTIM force element at every wheel.
//
// Construction builds the MJCF (rigid chassis on a free joint, one hinge per
// wheel about the chassis y axis, velocity servos, a heightfield), loads it,
// tunes the soil dampers and places the vehicle at its static sinkage.  step()
// is allocation-free: mj_step1, the soil wrench of every wheel into
// xfrc_applied (shifted from the wheel centre to the body COM), mj_step2.
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wtim/vehicle/terrain.h"
#include "wtim/vehicle/vehicle_spec.h"
#include "wtim/vehicle/wheel_force.h"

struct mjModel_;
struct mjData_;

namespace wtim::vehicle {

/// The MJCF text of a vehicle on a terrain (heights are filled in after load).
std::string build_mjcf(const VehicleSpec& spec, const Heightfield& terrain, double wheel_radius_m,
                       double wheel_width_m);

/// A heightfield sampled from the profile: z(x) integrates tan(slope(x)).
Heightfield make_terrain(const TerrainProfile& profile);

struct ChassisState {
  Eigen::Vector3d position_m;       ///< chassis COM, Sigma_0
  Eigen::Matrix3d R_0c;             ///< chassis frame in Sigma_0
  Eigen::Vector3d v_0_m_s;          ///< COM velocity, Sigma_0 (not the contact's Sigma_2)
  Eigen::Vector3d omega_0_rad_s;    ///< angular velocity, Sigma_0
  double yaw_rad, pitch_rad, roll_rad;  ///< Z-Y-X of R_0c
  double forward_speed_m_s() const { return v_0_m_s.dot(R_0c.col(0)); }
  double yaw_rate_rad_s() const { return omega_0_rad_s.z(); }
};

/// Whether a message of a HIL emulator due at due_s goes out at the physics
/// step whose bus time is bus_time_s: at the step nearest its due time, with
/// that step's state and time.  Nearest, not next: the bus clock is Unix time
/// (resolution 0.2 us at 1.7e9 s), and a message due on a step would otherwise
/// go out one step late whenever rounding put its due time a hair after it
/// (at 4 kHz every twentieth frame did, so a 10 ms stream jittered by
/// +-0.25 ms and the node lost one block mean in 40).
inline bool due_at_step(double due_s, double bus_time_s, double timestep_s) {
  return due_s <= bus_time_s + 0.5 * timestep_s;
}

class Simulation {
 public:
  explicit Simulation(const VehicleSpec& spec);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// One physics step of spec.timestep_s, commanding the drive profile.
  void step();
  /// As step(), with explicit wheel-speed commands per side [rad/s] and a
  /// front-to-rear split (see DriveProfile).
  void step(double left_rad_s, double right_rad_s, double split_rad_s = 0.0);

  double time_s() const;
  int num_wheels() const { return static_cast<int>(wheel_body_.size()); }
  const VehicleSpec& spec() const { return spec_; }
  const WheelResult& wheel(int i) const { return results_[static_cast<std::size_t>(i)]; }
  double wheel_speed_rad_s(int i) const;
  double wheel_angle_rad(int i) const;  ///< hinge angle since the start
  Eigen::Vector3d wheel_centre_velocity_m_s(int i) const;  ///< Sigma_0
  double wheel_command_rad_s(int i) const;
  double motor_torque_Nm(int i) const;  ///< actuator force on the hinge
  /// The torque the servo applied over the last step [N m].  The implicit
  /// integrator applies the actuator force at the step's start velocity plus
  /// its velocity derivative (-kv) times the velocity change, so at 1 kHz and
  /// kv = 200 N m s/rad the two differ by 0.2 s x the wheel's angular
  /// acceleration: 17 times the wheel's own inertia torque on the rover.
  /// This is what a drive's current would carry.
  double applied_motor_torque_Nm(int i) const { return applied_torque_Nm_[static_cast<std::size_t>(i)]; }
  long event_count(int wheel, WheelEvent e) const {
    return event_counts_[static_cast<std::size_t>(wheel)][static_cast<std::size_t>(e)];
  }
  ChassisState chassis() const;
  const std::string& mjcf() const { return mjcf_; }
  const Heightfield& terrain() const { return terrain_; }
  const std::vector<SoilClass>& soils() const { return soils_; }
  /// Contacts MuJoCo itself resolves (chassis on the ground; wheels have contype 0).
  int engine_contacts() const;

  /// Wall time spent computing wheel wrenches, when timing is on.
  void set_timing(bool on) { timing_ = on; }
  double wtim_wall_time_s() const { return wtim_wall_s_; }

  const mjModel_* model() const { return m_; }
  mjData_* data() { return d_; }

 private:
  void apply_wheel_wrenches();

  VehicleSpec spec_;
  Heightfield terrain_;
  SoilMap soil_map_;
  std::vector<SoilClass> soils_;
  WheelForceSettings settings_;
  std::string mjcf_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  int chassis_body_ = -1;
  std::vector<int> wheel_body_, wheel_dof_, wheel_qpos_, wheel_actuator_;
  std::vector<WheelResult> results_;
  std::vector<double> spin_before_rad_s_, applied_torque_Nm_;
  std::vector<std::array<long, kNumWheelEvents>> event_counts_;
  bool timing_ = false;
  double wtim_wall_s_ = 0.0;
};

}  // namespace wtim::vehicle
