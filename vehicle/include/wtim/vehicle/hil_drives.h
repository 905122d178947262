// The rover's ODrive drives, emulated from the simulated state (issue 7,
// scenario 3): what each controller would send on CAN Simple at its cyclic
// rates.  Encoder estimates at the motor side (hinge angle and speed times
// the gear ratio), Iq from the torque the hinge servo applied
// (Simulation::applied_motor_torque_Nm) through the drivetrain inverse of
// plant/ (the exact inverse of the node's decode), heartbeats in closed-loop
// control.  Frames are stamped to the microsecond, as candump -L and LCM's
// utime are, so that both logs carry the same instants.
//
// All memory is taken at construction; step() does not allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "wtim/drivers/can_frame.hpp"
#include "wtim/drivers/wheel_measurement.hpp"
#include "wtim/plant/cyclic_message.h"
#include "wtim/plant/frame_sink.h"
#include "wtim/vehicle/simulation.h"

namespace wtim::vehicle {

/// The drivetrain of every drive of `hil`, in drivers' terms.
drivers::DrivetrainConfig drivetrain_of(const HilSpec& hil);

class DriveEmulator {
 public:
  /// One drive per wheel of the vehicle, in VehicleSpec::wheels order.
  DriveEmulator(const HilSpec& hil, std::size_t num_wheels);

  /// Sends every cyclic frame due at or before `bus_time_s` [s, the logs'
  /// clock], carrying the wheels' state of `sim` now and stamped
  /// `bus_time_s`.  The first call starts every schedule.
  void step(const Simulation& sim, double bus_time_s, plant::FrameSink& sink);

  std::uint64_t frames_sent() const { return frames_sent_; }

 private:
  drivers::CanFrame encode(const Simulation& sim, std::size_t wheel, plant::Cyclic message, double bus_time_s);
  double noise(double sigma) { return sigma > 0.0 ? sigma * normal_(rng_) : 0.0; }

  HilSpec hil_;
  drivers::DrivetrainConfig drivetrain_;
  std::vector<plant::CyclicSchedule> schedules_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uint64_t frames_sent_ = 0;
  bool started_ = false;
};

}  // namespace wtim::vehicle
