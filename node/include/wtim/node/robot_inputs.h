// The non-CAN inputs of the node, as they arrive on LCM (or from the
// simulated plant): ground speed, wheel loads, attitude, drawbar pull and
// sinkage.  Owned by the estimation thread; fixed-size, no allocation.
//
// A CAN sample is matched to the ground speed at its own time: linear
// interpolation between the two messages around it, or the nearest one when
// it lies outside them by at most the alignment tolerance.  Anything farther
// is "misaligned" and the sample is not used (the caller counts it).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "wtim/drivers/wheel_measurement.hpp"
#include "wtim/node/node_config.h"
#include "wtim/attitude_t.hpp"
#include "wtim/body_rate_t.hpp"
#include "wtim/drawbar_t.hpp"
#include "wtim/ground_speed_t.hpp"
#include "wtim/sinkage_t.hpp"
#include "wtim/wheel_load_t.hpp"

namespace wtim::node {

/// Velocity of one wheel centre over ground in the wheel's heading frame.
struct WheelVelocity {
  double v_x_m_s = 0.0;  ///< along the heading
  double v_y_m_s = 0.0;  ///< across it, positive left
  double sigma_m_s = 0.0;
  /// The (earlier) ground-speed message it came from: samples of one block
  /// that share it share its error (sample_builder.h, set_input_noise).
  double message_time_s = -1e300;
};

/// A scalar measurement of one wheel with its time and sigma (<= 0: unknown).
struct TimedValue {
  double time_s = -1e300;
  double value = 0.0;
  double sigma = 0.0;
  bool valid = false;
};

/// Bits of health_t.stale_inputs.
enum InputBit : std::int32_t {
  kInputGroundSpeed = 1,
  kInputWheelLoad = 2,
  kInputAttitude = 4,
  kInputDrawbar = 8,
  kInputSinkage = 16,
  kInputBodyRate = 32,
};

/// Why an input message was refused (counted, never silently dropped).
enum class InputReject : std::uint8_t { kNone = 0, kNotFinite, kBadWheel, kOutOfOrder };

class RobotInputs {
 public:
  static constexpr std::size_t kHistory = 16;  ///< ground-speed messages kept for interpolation

  explicit RobotInputs(const NodeConfig* config) : config_(config) {}

  InputReject on_ground_speed(const ground_speed_t& m);
  InputReject on_wheel_load(const wheel_load_t& m);
  InputReject on_attitude(const attitude_t& m);
  InputReject on_body_rate(const body_rate_t& m);
  InputReject on_drawbar(const drawbar_t& m);
  InputReject on_sinkage(const sinkage_t& m);

  /// Velocity of `wheel` at `time_s`; false when no ground speed lies within
  /// the alignment tolerance.
  bool wheel_velocity(std::size_t wheel, double time_s, WheelVelocity* out) const;
  /// Distance the vehicle has travelled over the ground [m]: |v| between
  /// consecutive ground-speed messages, over gaps of at most input_stale_s.
  double distance_travelled_m() const { return distance_m_; }
  /// Time of the newest ground-speed message [s]; -1e300 before the first.
  double newest_ground_speed_s() const { return num_speeds_ > 0 ? speeds_[newest_].time_s : -1e300; }
  /// Load on `wheel` [N]: WTIM_WHEEL_LOAD when fresh, else the static load
  /// corrected by the attitude.  `from_config` says which; `sigma_N`, when
  /// given, gets the message's sigma (0: unknown or from the config).
  double wheel_load_N(std::size_t wheel, double time_s, bool* from_config, double* sigma_N = nullptr,
                      double* message_time_s = nullptr) const;
  /// Drawbar pull / lateral force / sinkage of `wheel` measured within the
  /// alignment tolerance of `time_s`, if any.
  const TimedValue* drawbar_N(std::size_t wheel, double time_s) const;
  const TimedValue* lateral_N(std::size_t wheel, double time_s) const;
  const TimedValue* sinkage_m(std::size_t wheel, double time_s) const;
  /// The vehicle's pitch rate [rad/s] (WTIM_BODY_RATE, the nearer of the two
  /// newest messages) within the alignment tolerance of `time_s`: the value
  /// and its sigma (0: unknown); nullptr when there is none.
  const TimedValue* pitch_rate_rad_s(double time_s) const;

  /// Bit field of InputBit for the channels that have been heard from but
  /// are now older than the stale timeout.  A channel never heard from is
  /// not stale: it is optional, except the ground speed, which is stale
  /// until it first arrives.
  std::int32_t stale_inputs(double now_s) const;
  std::uint64_t rejected() const { return rejected_; }
  void reset();

 private:
  struct GroundSpeed {
    double time_s = 0.0;
    ground_speed_t msg{};
  };
  WheelVelocity velocity_of(const ground_speed_t& m, std::size_t wheel) const;
  const TimedValue* aligned(const std::array<TimedValue, drivers::kMaxWheels>& v, std::size_t wheel,
                            double time_s) const;
  InputReject count(InputReject r);

  const NodeConfig* config_;
  std::array<GroundSpeed, kHistory> speeds_{};
  std::size_t num_speeds_ = 0;
  std::size_t newest_ = 0;
  double distance_m_ = 0.0;
  wheel_load_t loads_{};
  double loads_time_s_ = -1e300;
  attitude_t attitude_{};
  double attitude_time_s_ = -1e300;
  std::array<TimedValue, 2> pitch_rate_{};  ///< newest, and the one before
  std::array<TimedValue, drivers::kMaxWheels> drawbar_{};
  std::array<TimedValue, drivers::kMaxWheels> lateral_{};
  std::array<TimedValue, drivers::kMaxWheels> sinkage_{};
  double drawbar_time_s_ = -1e300;
  double sinkage_time_s_ = -1e300;
  std::uint64_t rejected_ = 0;
};

/// Seconds since the Unix epoch of an LCM utime [us].
constexpr double utime_to_s(std::int64_t utime) { return static_cast<double>(utime) * 1e-6; }
inline std::int64_t s_to_utime(double time_s) { return std::llround(time_s * 1e6); }

}  // namespace wtim::node
