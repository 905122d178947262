// Holds each wheel measurement until the ground speed of its own time has
// arrived, so that slip is taken from the two at one instant.
//
// The drives and the ground-speed source are not in phase: on the MuJoCo
// rover the four wheels' encoder frames come 0, 3, 5 and 8 ms after each
// 100 Hz WTIM_GROUND_SPEED.  Built on arrival, a measurement could only use
// the ground speed before it (held), so each wheel's slip lagged by its phase
// offset; where slip changes fast (1 % per 10 ms when a wheel slows down near
// zero slip, where torque is steepest in slip) that was a torque error of
// 0.3-0.7 N.m, the misfit of the rover replay (issue 16).  Held here, a
// measurement is built once a ground-speed message at or after its time has
// come, between the two messages around it (RobotInputs interpolates), or
// after `align_wait_s` with the speed there is, as before.  The price is up to
// that wait of latency on the estimation path; the feed-forward fast path
// does not wait.  The wait is its own bound, not the alignment tolerance: in
// the HIL guest the ground speed comes late and in bursts, and held for the
// guest's 0.25 s tolerance every estimate came 0.3 s after its newest frame
// (p99 1.5 s once, over scenario 5's limit).  This is the delayed fusion horizon of PX4 EKF2's
// buffers, for one kind of measurement.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "wtim/drivers/wheel_measurement.hpp"

namespace wtim::node {

class SampleAligner {
 public:
  /// 8 wheels at 1 kHz over a 50 ms tolerance is 400.
  static constexpr std::size_t kCapacity = 512;

  /// Queues `m`.  When full, the oldest is handed out first (`overflow`
  /// true): it is built with what is there, and counted.
  bool push(const drivers::WheelMeasurement& m, drivers::WheelMeasurement* overflow);
  /// The oldest measurement, once the ground speed has reached its time
  /// (`newest_input_s` >= its time) or it has waited `wait_s` at `now_s`.
  bool pop_ready(double newest_input_s, double now_s, double wait_s, drivers::WheelMeasurement* out);
  /// The oldest, whatever its state (at shutdown).
  bool pop(drivers::WheelMeasurement* out);
  std::size_t size() const { return size_; }
  std::uint64_t overflows() const { return overflows_; }

 private:
  std::array<drivers::WheelMeasurement, kCapacity> ring_{};
  std::size_t head_ = 0;  ///< the oldest
  std::size_t size_ = 0;
  std::uint64_t overflows_ = 0;
};

}  // namespace wtim::node
