#include "wtim/drivers/wheel_measurement.hpp"

#include <algorithm>
#include <cmath>

namespace wtim::drivers {

namespace {

constexpr double kNanosecondsToSeconds = 1e-9;

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }

bool fail(WheelConfigError& error, const char* field, double value, const char* reason) {
  error = WheelConfigError{field, value, reason};
  return false;
}

double ns_to_s(std::int64_t ns) { return static_cast<double>(ns) * kNanosecondsToSeconds; }

}  // namespace

bool validate(const WheelConfig& config, WheelConfigError& error) {
  if (config.num_wheels == 0 || config.num_wheels > kMaxWheels) {
    return fail(error, "wheels", static_cast<double>(config.num_wheels), "must list 1..8 wheels");
  }
  if (!(config.max_pair_skew_s >= 0.0) || !std::isfinite(config.max_pair_skew_s)) {
    return fail(error, "drivers.max_pair_skew_s", config.max_pair_skew_s, "must be >= 0");
  }
  for (std::size_t i = 0; i < config.num_wheels; ++i) {
    const WheelChannel& w = config.wheels[i];
    const DrivetrainConfig& d = w.drivetrain;
    if (w.wheel_index >= kMaxWheels) return fail(error, "wheels.index", w.wheel_index, "must be < 8");
    if (!positive_finite(d.torque_constant_Nm_per_A)) {
      return fail(error, "wheels.torque_constant_Nm_per_A", d.torque_constant_Nm_per_A, "must be > 0");
    }
    if (!positive_finite(d.gear_ratio)) return fail(error, "wheels.gear_ratio", d.gear_ratio, "must be > 0");
    if (!positive_finite(d.efficiency) || d.efficiency > 1.0) {
      return fail(error, "wheels.efficiency", d.efficiency, "must be in (0, 1]");
    }
    if (w.direction != 1 && w.direction != -1) return fail(error, "wheels.direction", w.direction, "must be 1 or -1");
    for (std::size_t j = 0; j < i; ++j) {
      if (config.wheels[j].node_id == w.node_id) return fail(error, "wheels.node_id", w.node_id, "used by two wheels");
      if (config.wheels[j].wheel_index == w.wheel_index) {
        return fail(error, "wheels.index", w.wheel_index, "used by two wheels");
      }
    }
  }
  return true;
}

double motor_torque_from_current_Nm(const DrivetrainConfig& drivetrain, double current_A) {
  return drivetrain.torque_constant_Nm_per_A * current_A;
}

double wheel_speed_from_motor_rad_s(const DrivetrainConfig& drivetrain, double motor_speed_rad_s) {
  return motor_speed_rad_s / drivetrain.gear_ratio;
}

double wheel_torque_from_motor_Nm(const DrivetrainConfig& drivetrain, double motor_torque_Nm,
                                  double motor_speed_rad_s) {
  const double ideal_Nm = motor_torque_Nm * drivetrain.gear_ratio;
  // At standstill the direction of power flow is undefined; treat it as
  // driving, since a stalled wheel in soil is pushed by its motor.
  const bool back_driven = motor_torque_Nm * motor_speed_rad_s < 0.0;
  return back_driven ? ideal_Nm / drivetrain.efficiency : ideal_Nm * drivetrain.efficiency;
}

int WheelAssembler::channel_of(std::uint8_t node_id) const {
  for (std::size_t i = 0; i < config_.num_wheels; ++i) {
    if (config_.wheels[i].node_id == node_id) return static_cast<int>(i);
  }
  return -1;
}

bool WheelAssembler::try_emit(std::size_t channel, WheelMeasurement& out) {
  Pending& p = pending_[channel];
  if (!p.has_speed || !p.has_torque) return false;
  if (std::fabs(p.speed_time_s - p.torque_time_s) > config_.max_pair_skew_s) {
    // Keep the newer half: its partner may still come.
    ++skewed_pairs_;
    if (p.speed_time_s < p.torque_time_s) {
      p.has_speed = false;
    } else {
      p.has_torque = false;
    }
    return false;
  }
  const WheelChannel& w = config_.wheels[channel];
  WheelMeasurement m;
  m.wheel_index = w.wheel_index;
  m.node_id = w.node_id;
  m.time_s = std::max(p.speed_time_s, p.torque_time_s);
  m.motor_speed_rad_s = p.motor_speed_rad_s;
  // The gearbox's power flow is decided in the motor's frame (torque and
  // speed of one sign: driving); the direction then maps both to the wheel's.
  const double sign = static_cast<double>(w.direction);
  m.wheel_speed_rad_s = sign * wheel_speed_from_motor_rad_s(w.drivetrain, p.motor_speed_rad_s);
  m.motor_current_A = p.motor_current_A;
  m.motor_torque_Nm = p.motor_torque_Nm;
  m.wheel_torque_Nm = sign * wheel_torque_from_motor_Nm(w.drivetrain, p.motor_torque_Nm, p.motor_speed_rad_s);
  m.torque_source = config_.torque_source;
  p = Pending{};
  out = m;
  return true;
}

bool WheelAssembler::update(const odrive::Message& message, WheelMeasurement& out) {
  const int c = channel_of(message.node_id);
  if (c < 0) {
    ++unmapped_nodes_;
    return false;
  }
  const auto channel = static_cast<std::size_t>(c);
  Pending& p = pending_[channel];
  const double t_s = ns_to_s(message.timestamp_ns);
  const DrivetrainConfig& d = config_.wheels[channel].drivetrain;
  const bool use_current = config_.torque_source == TorqueSource::kFromCurrent;
  if (message.command == odrive::Command::kGetEncoderEstimates) {
    p.has_speed = true;
    p.speed_time_s = t_s;
    p.motor_speed_rad_s = static_cast<double>(message.encoder.velocity_rev_s) * kTwoPi;
  } else if (message.command == odrive::Command::kGetIq && use_current) {
    p.has_torque = true;
    p.torque_time_s = t_s;
    p.motor_current_A = message.iq.measured_A;
    p.motor_torque_Nm = motor_torque_from_current_Nm(d, p.motor_current_A);
  } else if (message.command == odrive::Command::kGetTorques && !use_current) {
    p.has_torque = true;
    p.torque_time_s = t_s;
    p.motor_current_A = 0.0;
    p.motor_torque_Nm = message.torques.estimate_Nm;
  } else {
    return false;
  }
  return try_emit(channel, out);
}

bool WheelAssembler::update(const cia402::Sample& sample, WheelMeasurement& out) {
  const int c = channel_of(sample.node_id);
  if (c < 0) {
    ++unmapped_nodes_;
    return false;
  }
  const auto channel = static_cast<std::size_t>(c);
  Pending& p = pending_[channel];
  const double t_s = ns_to_s(sample.timestamp_ns);
  const DrivetrainConfig& d = config_.wheels[channel].drivetrain;
  if (sample.has(cia402::kHasVelocity)) {
    p.has_speed = true;
    p.speed_time_s = t_s;
    p.motor_speed_rad_s = sample.motor_velocity_rad_s;
  }
  if (config_.torque_source == TorqueSource::kFromCurrent && sample.has(cia402::kHasCurrent)) {
    p.has_torque = true;
    p.torque_time_s = t_s;
    p.motor_current_A = sample.motor_current_A;
    p.motor_torque_Nm = motor_torque_from_current_Nm(d, sample.motor_current_A);
  } else if (config_.torque_source == TorqueSource::kFromDriveEstimate && sample.has(cia402::kHasTorque)) {
    p.has_torque = true;
    p.torque_time_s = t_s;
    p.motor_current_A = 0.0;
    p.motor_torque_Nm = sample.motor_torque_Nm;
  }
  return try_emit(channel, out);
}

}  // namespace wtim::drivers
