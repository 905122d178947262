// A vehicle scenario read from TOML (data/vehicle/*.toml): the multibody
// vehicle (rigid chassis, driven wheels on hinges, no suspension), the soil
// and its map, the terrain, the wheel-speed profile and the step settings.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wtim/params.h"

namespace wtim::vehicle {

struct WheelMount {
  std::string name;
  Eigen::Vector3d position_m;  ///< wheel centre in the chassis frame (x forward, y left, z up)
  int side = +1;               ///< +1 left, -1 right (drive profile side)
  /// Share of the drive profile's front-to-rear split this wheel gets: +1 on
  /// the first axle, -1 on the last, linear between (0 with one axle).
  double split_share = 0.0;
};

/// A rectangle of another soil class in the soil map.
struct SoilPatch {
  std::string soil_file;
  double x_min_m, x_max_m, y_min_m, y_max_m;
};

/// Piecewise-linear commanded wheel speeds, per side [rad/s], plus an
/// optional front-to-rear split: wheel i is commanded its side's speed +
/// split_share_i * split.  A split drives the front axle against the rear
/// one, so that slip varies on a straight course (empty: no split).
struct DriveProfile {
  std::vector<double> time_s, left_rad_s, right_rad_s, split_rad_s;
  double left_at(double t_s) const;
  double right_at(double t_s) const;
  double split_at(double t_s) const;
};

/// The rover as the plant of the onboard node ([hil], optional): what its
/// ODrive drives send on CAN and what its other sensors publish on LCM.
struct HilSpec {
  bool enabled = false;               ///< a [hil] table was given
  std::vector<int> node_ids;          ///< ODrive CAN node id per wheel, in `wheels` order
  double torque_constant_Nm_per_A = 0.0;  ///< motor K_t
  double gear_ratio = 1.0;            ///< motor revolutions per wheel revolution
  double efficiency = 1.0;            ///< gearbox, in (0, 1]
  double encoder_hz = 100.0;          ///< Get_Encoder_Estimates per wheel
  double iq_hz = 100.0;               ///< Get_Iq per wheel
  double heartbeat_hz = 10.0;
  double inputs_hz = 100.0;           ///< WTIM_GROUND_SPEED (and WTIM_WHEEL_LOAD, WTIM_SINKAGE)
  double epoch_s = 1.7e9;             ///< [s] Unix time of simulated t = 0, the logs' common clock
  bool load_sensor = true;            ///< publish WTIM_WHEEL_LOAD (the simulated normal forces)
  bool sinkage_sensor = false;        ///< publish WTIM_SINKAGE
  bool body_rate_sensor = false;      ///< publish WTIM_BODY_RATE (a gyro on the chassis)
  // One standard deviation of each sensor's Gaussian noise (0: none).
  double velocity_noise_rev_s = 0.0;  ///< [rev/s] encoder velocity, motor side
  double current_noise_A = 0.0;       ///< [A] measured Iq
  double ground_speed_noise_m_s = 0.0;
  double load_noise_N = 0.0;
  double sinkage_noise_m = 0.0;
  double gyro_noise_rad_s = 0.0;      ///< [rad/s] each body rate
  std::uint64_t seed = 1;
  std::string interface = "can0";     ///< the candump log's interface name
};

/// Terrain z(x) whose slope angle is piecewise linear in x (held outside the
/// breakpoints), uniform in y.  Flat: one breakpoint at 0 deg.
struct TerrainProfile {
  double x_min_m = -10, x_max_m = 10, y_min_m = -10, y_max_m = 10, spacing_m = 0.25;
  std::vector<double> slope_x_m{0.0}, slope_deg{0.0};
  double slope_deg_at(double x_m) const;
};

struct VehicleSpec {
  std::string name;
  std::string soil_file;                ///< class 0 of the soil map (absolute after loading)
  std::vector<SoilPatch> soil_patches;  ///< classes 1.. in order
  double chassis_mass_kg = 0;
  Eigen::Vector3d chassis_size_m = Eigen::Vector3d::Zero();  ///< box full lengths
  double wheel_mass_kg = 0;
  double wheel_armature_kg_m2 = 0;      ///< reflected motor and gearbox inertia on the axle
  std::vector<WheelMount> wheels;
  double motor_gain_N_m_s = 0;          ///< velocity servo: tau = kv (w_cmd - w)
  double motor_torque_limit_Nm = 0;
  DriveProfile drive;
  TerrainProfile terrain;
  double start_x_m = 0, start_y_m = 0, start_yaw_deg = 0;
  double timestep_s = 1e-3;
  double damping_ratio = 1.0;           ///< of the normal soil damper at the static load
  double standstill_speed_m_s = 0.01;
  double gravity_m_s2 = 9.81;
  HilSpec hil;

  double total_mass_kg() const { return chassis_mass_kg + wheel_mass_kg * static_cast<double>(wheels.size()); }
  /// Equal share of the weight on flat ground [N].
  double static_wheel_load_N() const { return total_mass_kg() * gravity_m_s2 / static_cast<double>(wheels.size()); }
};

/// Reads a scenario file; relative soil paths are relative to the file.
/// Throws std::runtime_error naming the key.
VehicleSpec load_vehicle_spec(const std::string& path);

}  // namespace wtim::vehicle
