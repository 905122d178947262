#include "wtim/lcm_inputs/input_messages.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace wtim::lcm_inputs {

namespace {
void check_index(std::size_t wheel_index, int max_wheels, const char* message) {
  if (wheel_index >= static_cast<std::size_t>(max_wheels)) {
    throw std::invalid_argument(std::string(message) + ": wheel index " + std::to_string(wheel_index) +
                                " beyond MAX_WHEELS = " + std::to_string(max_wheels));
  }
}
}  // namespace

std::int64_t s_to_utime(double time_s) { return std::llround(time_s * 1e6); }

double sigma_or_unknown(double sigma) { return sigma > 0.0 ? sigma : kUnknownSigma; }

ground_speed_t ground_speed_message(std::int64_t utime, double v_x_m_s, double v_y_m_s, double yaw_rate_rad_s,
                                    double sigma_m_s, const std::vector<WheelVelocity>& wheels) {
  ground_speed_t m{};
  m.utime = utime;
  m.source = ground_speed_t::SOURCE_PER_WHEEL;
  m.v_x_m_s = v_x_m_s;
  m.v_y_m_s = v_y_m_s;
  m.yaw_rate_rad_s = yaw_rate_rad_s;
  m.sigma_m_s = sigma_or_unknown(sigma_m_s);
  for (const WheelVelocity& w : wheels) {
    check_index(w.wheel_index, ground_speed_t::MAX_WHEELS, "ground_speed_t");
    m.wheel_v_x_m_s[w.wheel_index] = w.v_x_m_s;
    m.wheel_v_y_m_s[w.wheel_index] = w.v_y_m_s;
    m.wheel_valid[w.wheel_index] = w.valid;
    m.num_wheels = static_cast<std::int8_t>(std::max<std::size_t>(static_cast<std::size_t>(m.num_wheels), w.wheel_index + 1));
  }
  return m;
}

wheel_load_t wheel_load_message(std::int64_t utime, const std::vector<WheelLoad>& wheels) {
  wheel_load_t m{};
  m.utime = utime;
  for (const WheelLoad& w : wheels) {
    check_index(w.wheel_index, wheel_load_t::MAX_WHEELS, "wheel_load_t");
    m.normal_load_N[w.wheel_index] = w.load_N;
    m.sigma_N[w.wheel_index] = sigma_or_unknown(w.sigma_N);
    m.valid[w.wheel_index] = w.valid;
    m.num_wheels = static_cast<std::int8_t>(std::max<std::size_t>(static_cast<std::size_t>(m.num_wheels), w.wheel_index + 1));
  }
  return m;
}

drawbar_t drawbar_message(std::int64_t utime, std::size_t wheel_index, double drawbar_pull_N, double lateral_force_N,
                          double sigma_N) {
  drawbar_t m{};
  m.utime = utime;
  m.wheel_index = static_cast<std::int8_t>(wheel_index);
  m.drawbar_pull_N = drawbar_pull_N;
  m.lateral_force_N = lateral_force_N;
  m.sigma_N = sigma_or_unknown(sigma_N);
  return m;
}

sinkage_t sinkage_message(std::int64_t utime, std::size_t wheel_index, double sinkage_m, double sigma_m) {
  sinkage_t m{};
  m.utime = utime;
  m.wheel_index = static_cast<std::int8_t>(wheel_index);
  m.sinkage_m = sinkage_m;
  m.sigma_m = sigma_or_unknown(sigma_m);
  return m;
}

body_rate_t body_rate_message(std::int64_t utime, double roll_rate_rad_s, double pitch_rate_rad_s,
                              double yaw_rate_rad_s, double sigma_rad_s) {
  body_rate_t m{};
  m.utime = utime;
  m.roll_rate_rad_s = roll_rate_rad_s;
  m.pitch_rate_rad_s = pitch_rate_rad_s;
  m.yaw_rate_rad_s = yaw_rate_rad_s;
  m.sigma_rad_s = sigma_or_unknown(sigma_rad_s);
  return m;
}

}  // namespace wtim::lcm_inputs
