// The rover's sensors besides its drives, emulated from the simulated state
// (issue 7, scenario 3), as the LCM messages the onboard node reads:
//   WTIM_GROUND_SPEED  per wheel: the wheel-centre velocity in its heading frame
//   WTIM_WHEEL_LOAD    the simulated normal contact forces (hil.load_sensor)
//   WTIM_SINKAGE       the simulated sinkage per wheel (hil.sinkage_sensor)
//   WTIM_BODY_RATE     the chassis' angular velocity in its frame (hil.body_rate_sensor)
// and never WTIM_DRAWBAR: a rover has no drawbar-pull sensor.  Written
// straight into an LCM log file (lcm::LogFile), stamped on the logs' clock.
#pragma once

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "wtim/body_rate_t.hpp"
#include "wtim/ground_speed_t.hpp"
#include "wtim/sinkage_t.hpp"
#include "wtim/vehicle/simulation.h"
#include "wtim/wheel_load_t.hpp"

namespace wtim::vehicle {

/// Velocity of a wheel centre in its heading frame [m/s]: x along the
/// chassis' forward axis projected on the ground plane under the wheel, y =
/// N x x (left), as a ground-speed sensor on the wheel would see it.
struct HeadingVelocity {
  double v_x_m_s = 0.0;
  double v_y_m_s = 0.0;
};
HeadingVelocity heading_velocity(const Simulation& sim, int wheel);

/// The normal contact force on a wheel [N]: soil plus damper along N (what a
/// load cell in the axle would carry), 0 in the air.
double normal_load_N(const Simulation& sim, int wheel);

class InputEmulator {
 public:
  InputEmulator(const HilSpec& hil, std::size_t num_wheels);

  /// The messages of every instant due at or before `bus_time_s` [s], with
  /// the state of `sim` now, stamped `bus_time_s`.
  void step(const Simulation& sim, double bus_time_s, lcm::LogFile* log);

  std::uint64_t events_written() const { return events_written_; }
  std::uint64_t write_failures() const { return write_failures_; }

  ground_speed_t ground_speed(const Simulation& sim, std::int64_t utime);
  wheel_load_t wheel_load(const Simulation& sim, std::int64_t utime);
  sinkage_t sinkage(const Simulation& sim, int wheel, std::int64_t utime);
  body_rate_t body_rate(const Simulation& sim, std::int64_t utime);

 private:
  template <typename Message>
  void write(lcm::LogFile* log, const char* channel, const Message& message, std::int64_t utime);
  double noise(double sigma) { return sigma > 0.0 ? sigma * normal_(rng_) : 0.0; }

  HilSpec hil_;
  std::size_t num_wheels_;
  std::vector<std::uint8_t> buffer_;  ///< encode buffer, sized at construction
  std::mt19937_64 rng_;
  /// The gyro's own stream: turning it on leaves the other sensors' draws, and so the logs of a seed, as they were.
  std::mt19937_64 gyro_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double start_s_ = 0.0;
  std::int64_t ticks_ = 0;
  bool started_ = false;
  std::uint64_t events_written_ = 0;
  std::uint64_t write_failures_ = 0;
};

}  // namespace wtim::vehicle
