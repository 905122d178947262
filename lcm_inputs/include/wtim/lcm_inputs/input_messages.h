// The one builder of the node's LCM input messages (WTIM_GROUND_SPEED,
// WTIM_WHEEL_LOAD, WTIM_DRAWBAR, WTIM_SINKAGE, WTIM_BODY_RATE), for everything that stands
// in for a robot's sensors: the simulated plant (wtim::sim, wtim-plant) and
// the MuJoCo vehicle's HIL logs.  Two rules, once:
//   - per-wheel arrays are indexed by the robot's wheel index (the node's
//     [wheels] order), never by the order a simulator keeps its wheels in;
//     num_wheels is the largest index + 1;
//   - an unknown sigma is kUnknownSigma (-1), which the messages define as
//     "<= 0 if unknown"; a sigma of 0 is not a measurement's.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "wtim/body_rate_t.hpp"
#include "wtim/drawbar_t.hpp"
#include "wtim/ground_speed_t.hpp"
#include "wtim/sinkage_t.hpp"
#include "wtim/wheel_load_t.hpp"

namespace wtim::lcm_inputs {

inline constexpr double kUnknownSigma = -1.0;

/// [s] of a clock to the messages' utime [us], rounded.
std::int64_t s_to_utime(double time_s);

/// A sigma as the messages carry it: the value when > 0, else kUnknownSigma.
double sigma_or_unknown(double sigma);

/// One wheel's velocity over ground in its heading frame.
struct WheelVelocity {
  std::size_t wheel_index = 0;  ///< the robot's wheel number (node [wheels] order)
  double v_x_m_s = 0.0;
  double v_y_m_s = 0.0;
  bool valid = false;
};

/// SOURCE_PER_WHEEL ground speed: the body velocity and every wheel's.
/// Throws std::invalid_argument for a wheel index beyond MAX_WHEELS.
ground_speed_t ground_speed_message(std::int64_t utime, double v_x_m_s, double v_y_m_s, double yaw_rate_rad_s,
                                    double sigma_m_s, const std::vector<WheelVelocity>& wheels);

struct WheelLoad {
  std::size_t wheel_index = 0;
  double load_N = 0.0;
  double sigma_N = 0.0;
  bool valid = false;
};
wheel_load_t wheel_load_message(std::int64_t utime, const std::vector<WheelLoad>& wheels);

drawbar_t drawbar_message(std::int64_t utime, std::size_t wheel_index, double drawbar_pull_N, double lateral_force_N,
                          double sigma_N);
sinkage_t sinkage_message(std::int64_t utime, std::size_t wheel_index, double sinkage_m, double sigma_m);

/// The vehicle's angular velocity in its body frame (a gyro), signs as attitude_t's angles.
body_rate_t body_rate_message(std::int64_t utime, double roll_rate_rad_s, double pitch_rate_rad_s,
                              double yaw_rate_rad_s, double sigma_rad_s);

}  // namespace wtim::lcm_inputs
