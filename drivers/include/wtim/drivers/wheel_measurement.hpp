// From motor-controller telemetry to wheel quantities.
//
// Drivetrain knowledge only (torque constant, gearbox, efficiency, which node
// drives which wheel); nothing here knows about soil.  The config is a plain
// struct; the node's TOML parser fills it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "wtim/drivers/cia402_tpdo.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"

namespace wtim::drivers {

constexpr std::size_t kMaxWheels = 8;
constexpr double kTwoPi = 6.283185307179586476925;

struct DrivetrainConfig {
  double torque_constant_Nm_per_A = 0.0;  ///< motor K_t [N.m/A] (q-axis current)
  double gear_ratio = 1.0;                ///< motor revolutions per wheel revolution [-]
  double efficiency = 1.0;                ///< gearbox efficiency in (0, 1] [-]
};

/// Where the motor torque of a measurement came from.
enum class TorqueSource : std::uint8_t {
  kFromCurrent = 0,        ///< K_t * measured current
  kFromDriveEstimate = 1,  ///< the drive's own torque estimate (ODrive Get_Torques, CiA 0x6077)
};

struct WheelChannel {
  std::uint8_t node_id = 0;      ///< CAN node id of the wheel's drive
  std::uint8_t wheel_index = 0;  ///< 0-based, < kMaxWheels; the robot's wheel numbering
  DrivetrainConfig drivetrain;
  /// +1 or -1: the sign that turns the drive's positive rotation into the
  /// wheel's forward rotation.  Mirrored motors (the left side of most
  /// rovers) are -1; the wheel's speed and torque then change sign, the
  /// motor's stay as the drive reports them.
  std::int8_t direction = 1;
};

struct WheelConfig {
  std::array<WheelChannel, kMaxWheels> wheels{};
  std::size_t num_wheels = 0;
  TorqueSource torque_source = TorqueSource::kFromCurrent;
  /// Speed and current of one wheel arrive in separate frames; they are paired
  /// only if their receive times differ by at most this [s].
  double max_pair_skew_s = 0.005;
};

struct WheelMeasurement {
  std::uint8_t wheel_index = 0;
  std::uint8_t node_id = 0;
  double time_s = 0.0;              ///< [s] since the Unix epoch, the later of the paired frames
  double motor_speed_rad_s = 0.0;   ///< [rad/s] motor shaft, as the drive reports it
  double wheel_speed_rad_s = 0.0;   ///< [rad/s] wheel, after the gearbox, > 0 forward
  double motor_current_A = 0.0;     ///< [A] q-axis (0 if the drive sent torque only)
  double motor_torque_Nm = 0.0;     ///< [N.m] motor shaft, as the drive reports it
  double wheel_torque_Nm = 0.0;     ///< [N.m] wheel, after gearbox ratio and losses, > 0 driving forward
  TorqueSource torque_source = TorqueSource::kFromCurrent;
};

struct WheelConfigError {
  const char* field = "";
  double value = 0.0;
  const char* reason = "";
};

/// Checks ratios, efficiencies, directions (+-1) and that node ids and wheel
/// indices are unique.
bool validate(const WheelConfig& config, WheelConfigError& error);

/// Motor torque [N.m] = K_t [N.m/A] * current [A].
double motor_torque_from_current_Nm(const DrivetrainConfig& drivetrain, double current_A);

/// Wheel speed [rad/s] = motor speed / gear ratio.
double wheel_speed_from_motor_rad_s(const DrivetrainConfig& drivetrain, double motor_speed_rad_s);

/// Wheel torque [N.m] from motor torque.  When the motor drives the wheel
/// (torque and speed of one sign) the gearbox loses power on the way out:
/// T_wheel = T_motor * N * eta.  When the wheel back-drives the motor
/// (braking, downhill) the loss is on the way in: T_wheel = T_motor * N / eta.
double wheel_torque_from_motor_Nm(const DrivetrainConfig& drivetrain, double motor_torque_Nm,
                                  double motor_speed_rad_s);

/// Pairs speed and current/torque telemetry per wheel into WheelMeasurements.
/// Fixed-size state, no allocation.
class WheelAssembler {
 public:
  /// `config` must have passed validate().
  explicit WheelAssembler(const WheelConfig& config) : config_(config) {}

  /// Feeds one decoded ODrive message.  Returns true and fills `out` when it
  /// completes a speed + torque pair for a configured wheel.
  bool update(const odrive::Message& message, WheelMeasurement& out);

  /// Same for a CiA 402 TPDO sample (which may carry both at once).
  bool update(const cia402::Sample& sample, WheelMeasurement& out);

  std::uint64_t unmapped_nodes() const { return unmapped_nodes_; }
  std::uint64_t skewed_pairs() const { return skewed_pairs_; }  ///< pairs refused for max_pair_skew_s

 private:
  struct Pending {
    bool has_speed = false;
    bool has_torque = false;
    double speed_time_s = 0.0;
    double torque_time_s = 0.0;
    double motor_speed_rad_s = 0.0;
    double motor_current_A = 0.0;
    double motor_torque_Nm = 0.0;
  };

  int channel_of(std::uint8_t node_id) const;
  bool try_emit(std::size_t channel, WheelMeasurement& out);

  WheelConfig config_;
  std::array<Pending, kMaxWheels> pending_{};
  std::uint64_t unmapped_nodes_ = 0;
  std::uint64_t skewed_pairs_ = 0;
};

}  // namespace wtim::drivers
