// What the simulated plant is: the truth soil (and how it changes along the
// run), the wheels and their drivetrains, the drive profile, the CAN message
// rates, the sensor noise and the seed.  A plain struct that the node builds
// in code or reads from the [plant] table of a wtim config.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wtim/config/config_reader.h"
#include "wtim/config/model_config.h"
#include "wtim/drivers/wheel_measurement.hpp"

namespace wtim::plant {

/// One to four wheels: the robots this plant stands in for.
constexpr std::size_t kMaxPlantWheels = 4;
static_assert(kMaxPlantWheels <= drivers::kMaxWheels, "the node's assembler must hold every plant wheel");

struct PlantWheel {
  std::uint8_t node_id = 0;      ///< ODrive CAN node id (0..63)
  std::uint8_t wheel_index = 0;  ///< the robot's wheel numbering, < kMaxPlantWheels
  drivers::DrivetrainConfig drivetrain;
  std::int8_t direction = 1;  ///< +1, or -1 for a mirrored motor (drivers::WheelChannel::direction)
  double load_N = 0.0;       ///< [N] vertical load the wheel carries
  double sweep_phase = 0.0;  ///< [-] offset of this wheel's slip sweep, a fraction of its period
};

/// Constant speed over ground, and a triangle-wave slip sweep per wheel.
struct DriveProfile {
  double ground_speed_m_s = 0.1;  ///< [m/s] |v| of every wheel centre
  double slip_min = 0.05;         ///< [-] bottom of the sweep
  double slip_max = 0.6;          ///< [-] top of the sweep, < 1
  double sweep_period_s = 20.0;   ///< [s] slip_min -> slip_max -> slip_min
  double slip_angle_rad = 0.0;    ///< [rad] beta, the same for every wheel
};

/// Cyclic message rates per wheel [Hz]; 0 means "only on RTR request".
struct MessageRates {
  double encoder_hz = 100.0;  ///< Get_Encoder_Estimates
  double iq_hz = 100.0;       ///< Get_Iq
  double heartbeat_hz = 10.0;
  double torques_hz = 0.0;      ///< Get_Torques
  double bus_voltage_hz = 0.0;  ///< Get_Bus_Voltage_Current
};

/// One standard deviation of each sensor's Gaussian noise; 0 turns it off.
struct SensorNoise {
  double velocity_rev_s = 0.0;    ///< [rev/s] encoder velocity, motor side
  double current_A = 0.0;         ///< [A] measured Iq
  double ground_speed_m_s = 0.0;  ///< [m/s] v_x and v_y, vehicle and per wheel
  double drawbar_N = 0.0;         ///< [N] drawbar pull and lateral force
  double sinkage_m = 0.0;         ///< [m]
};

/// Which of the optional robot inputs exist (a testbed has a force sensor).
struct RobotSensors {
  bool drawbar = false;
  bool sinkage = false;
};

/// The truth from `start_s` on: the base model with this phase's soil.
struct TruthPhase {
  std::string name;    ///< e.g. the [plant.schedule.<name>] key
  double start_s = 0;  ///< [s] since the plant's first step
  ModelConfig model;
};

struct PlantConfig {
  /// The base truth: the config's [soil]/[wheel]/[model]/[effects], plus the
  /// effects only the truth has ([plant.effects.*], e.g. slip_sinkage and
  /// drivetrain_friction, which the estimator may not model).
  ModelConfig truth;
  /// Sorted by start_s; the first starts at 0.  Empty means `truth` throughout.
  std::vector<TruthPhase> schedule;
  std::vector<PlantWheel> wheels;
  DriveProfile drive;
  MessageRates rates;
  SensorNoise noise;
  RobotSensors sensors;
  double lifted_time_constant_s = 0.05;  ///< [s] first-order velocity response in lifted mode
  double reboot_idle_s = 0.2;            ///< [s] after a reboot: axis idle (state 1) before closed loop
  /// [s] The soil contact is solved again at most this often per wheel, and
  /// held in between (the telemetry still goes out at its own rates); 0
  /// solves it for every message.  Under emulation the contact solve, not
  /// the bus, is what a plant of four wheels at 100 Hz cannot keep up with.
  double contact_period_s = 0.0;
  double bus_voltage_V = 24.0;           ///< [V] DC bus, for Get_Bus_Voltage_Current
  std::uint64_t seed = 1;                ///< std::mt19937_64 seed of the sensor noise
};

/// What is wrong with a PlantConfig: the config key, its value, and why.
struct PlantError {
  std::string field;
  double value = 0.0;
  std::string reason;

  std::string message() const;
};

/// Reads the base model and the [plant] table of a wtim config with the
/// strict reader; relative soil files of the schedule are resolved against
/// `base_dir`.  Throws ConfigError naming the key and value.  The caller
/// calls reader.reject_unknown() once every part has read its tables.
PlantConfig read_plant_config(const ConfigReader& reader, const std::string& base_dir);

/// Loads a file that holds a model and a [plant] table only.
PlantConfig load_plant_config(const std::string& path);

/// Checks everything the plant relies on; fills `error` on the first problem.
bool validate(const PlantConfig& config, PlantError* error);
bool validate(const PlantConfig& config, std::string* error);

/// The phases the plant runs: `schedule`, or `truth` alone from 0.
std::vector<TruthPhase> effective_schedule(const PlantConfig& config);

/// The drivers' wheel map of the plant's wheels, for the node's WheelAssembler.
drivers::WheelConfig wheel_config(const PlantConfig& config);

}  // namespace wtim::plant
