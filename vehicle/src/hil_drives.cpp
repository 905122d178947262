#include "wtim/vehicle/hil_drives.h"

#include <cmath>

#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/plant/drivetrain_inverse.h"
#include "wtim/plant/wheel_truth.h"

namespace wtim::vehicle {

namespace odrive = drivers::odrive;

namespace {
constexpr double kSecondsToMicroseconds = 1e6;
constexpr std::int64_t kNanosecondsPerMicrosecond = 1000;
constexpr plant::Cyclic kSent[] = {plant::Cyclic::kHeartbeat, plant::Cyclic::kEncoder, plant::Cyclic::kIq};
}  // namespace

drivers::DrivetrainConfig drivetrain_of(const HilSpec& hil) {
  drivers::DrivetrainConfig d;
  d.torque_constant_Nm_per_A = hil.torque_constant_Nm_per_A;
  d.gear_ratio = hil.gear_ratio;
  d.efficiency = hil.efficiency;
  return d;
}

DriveEmulator::DriveEmulator(const HilSpec& hil, std::size_t num_wheels)
    : hil_(hil), drivetrain_(drivetrain_of(hil)), schedules_(num_wheels), rng_(hil.seed) {}

void DriveEmulator::step(const Simulation& sim, double bus_time_s, plant::FrameSink& sink) {
  if (!started_) {
    plant::MessageRates rates;
    rates.encoder_hz = hil_.encoder_hz;
    rates.iq_hz = hil_.iq_hz;
    rates.heartbeat_hz = hil_.heartbeat_hz;
    rates.torques_hz = 0.0;
    rates.bus_voltage_hz = 0.0;
    for (std::size_t w = 0; w < schedules_.size(); ++w) schedules_[w].start(rates, bus_time_s, w, schedules_.size());
    started_ = true;
  }
  for (std::size_t w = 0; w < schedules_.size(); ++w) {
    for (const plant::Cyclic m : kSent) {
      // A drive is sampled at the physics step (due_at_step).
      while (due_at_step(schedules_[w].due_s(m), bus_time_s, sim.spec().timestep_s)) {
        sink.send(encode(sim, w, m, bus_time_s));
        schedules_[w].advance(m);
        ++frames_sent_;
      }
    }
  }
}

drivers::CanFrame DriveEmulator::encode(const Simulation& sim, std::size_t wheel, plant::Cyclic message,
                                        double bus_time_s) {
  const int i = static_cast<int>(wheel);
  const auto node = static_cast<std::uint8_t>(hil_.node_ids[wheel]);
  const plant::MotorState motor =
      plant::motor_from_wheel(drivetrain_, 1, sim.wheel_speed_rad_s(i), sim.applied_motor_torque_Nm(i));
  drivers::CanFrame frame;
  switch (message) {
    case plant::Cyclic::kEncoder: {
      const double position_rev = sim.wheel_angle_rad(i) * hil_.gear_ratio / drivers::kTwoPi;
      const double velocity_rev_s = plant::rev_per_s(motor.speed_rad_s) + noise(hil_.velocity_noise_rev_s);
      frame = odrive::encode_encoder_estimates(
          node, odrive::EncoderEstimates{static_cast<float>(position_rev), static_cast<float>(velocity_rev_s)});
      break;
    }
    case plant::Cyclic::kIq: {
      const double measured_A = motor.current_A + noise(hil_.current_noise_A);
      frame = odrive::encode_iq(node, odrive::Iq{static_cast<float>(motor.current_A), static_cast<float>(measured_A)});
      break;
    }
    default:
      frame = odrive::encode_heartbeat(node, odrive::Heartbeat{0, plant::kAxisStateClosedLoop, 0, true});
      break;
  }
  // At Unix time a double resolves about 0.24 us: round to the microsecond
  // first, as the LCM utime of the same instant is.
  frame.timestamp_ns = std::llround(bus_time_s * kSecondsToMicroseconds) * kNanosecondsPerMicrosecond;
  frame.timestamp_source = drivers::TimestampSource::kUserspace;
  return frame;
}

}  // namespace wtim::vehicle
