#include "wtim/vehicle/hil_inputs.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wtim/lcm_inputs/channels.h"
#include "wtim/lcm_inputs/input_messages.h"

namespace wtim::vehicle {

namespace {
/// The noise streams of the drives and of these sensors must differ.
constexpr std::uint64_t kSeedOffset = 0x9E3779B97F4A7C15ULL;
constexpr std::uint64_t kGyroSeedOffset = 0xC2B2AE3D27D4EB4FULL;
}  // namespace

HeadingVelocity heading_velocity(const Simulation& sim, int wheel) {
  const Eigen::Vector3d& N = sim.wheel(wheel).contact.normal_0;
  const Eigen::Vector3d forward = sim.chassis().R_0c.col(0);
  const Eigen::Vector3d x = (forward - forward.dot(N) * N).normalized();
  const Eigen::Vector3d y = N.cross(x);
  const Eigen::Vector3d v = sim.wheel_centre_velocity_m_s(wheel);
  return {v.dot(x), v.dot(y)};
}

double normal_load_N(const Simulation& sim, int wheel) {
  const WheelResult& w = sim.wheel(wheel);
  return std::max(w.force_0_N.dot(w.contact.normal_0), 0.0);
}

InputEmulator::InputEmulator(const HilSpec& hil, std::size_t num_wheels)
    : hil_(hil), num_wheels_(num_wheels), rng_(hil.seed ^ kSeedOffset), gyro_rng_(hil.seed ^ kGyroSeedOffset) {
  if (num_wheels > static_cast<std::size_t>(ground_speed_t::MAX_WHEELS)) {
    throw std::runtime_error("hil: at most " + std::to_string(ground_speed_t::MAX_WHEELS) + " wheels, not " +
                             std::to_string(num_wheels));
  }
  const ground_speed_t g{};
  const wheel_load_t l{};
  const sinkage_t s{};
  const body_rate_t b{};
  buffer_.resize(static_cast<std::size_t>(
      std::max({g.getEncodedSize(), l.getEncodedSize(), s.getEncodedSize(), b.getEncodedSize()})));
}

ground_speed_t InputEmulator::ground_speed(const Simulation& sim, std::int64_t utime) {
  const ChassisState c = sim.chassis();
  // The noise draws keep their order (body x, body y, then each wheel's x
  // and y): the HIL logs of a seed stay the same.
  const double v_x = c.v_0_m_s.dot(c.R_0c.col(0)) + noise(hil_.ground_speed_noise_m_s);
  const double v_y = c.v_0_m_s.dot(c.R_0c.col(1)) + noise(hil_.ground_speed_noise_m_s);
  std::vector<lcm_inputs::WheelVelocity> wheels;
  for (std::size_t i = 0; i < num_wheels_; ++i) {  // the simulation's wheel i is the node's wheel i
    const HeadingVelocity v = heading_velocity(sim, static_cast<int>(i));
    const double wheel_v_x = v.v_x_m_s + noise(hil_.ground_speed_noise_m_s);
    const double wheel_v_y = v.v_y_m_s + noise(hil_.ground_speed_noise_m_s);
    wheels.push_back({i, wheel_v_x, wheel_v_y, true});
  }
  return lcm_inputs::ground_speed_message(utime, v_x, v_y, c.omega_0_rad_s.dot(c.R_0c.col(2)),
                                          hil_.ground_speed_noise_m_s, wheels);
}

wheel_load_t InputEmulator::wheel_load(const Simulation& sim, std::int64_t utime) {
  std::vector<lcm_inputs::WheelLoad> wheels;
  for (std::size_t i = 0; i < num_wheels_; ++i) {
    // A load cell cannot read below zero: the noise is clipped there.
    wheels.push_back({i, std::max(normal_load_N(sim, static_cast<int>(i)) + noise(hil_.load_noise_N), 0.0),
                      hil_.load_noise_N, true});
  }
  return lcm_inputs::wheel_load_message(utime, wheels);
}

sinkage_t InputEmulator::sinkage(const Simulation& sim, int wheel, std::int64_t utime) {
  return lcm_inputs::sinkage_message(utime, static_cast<std::size_t>(wheel),
                                     sim.wheel(wheel).model.sinkage_m + noise(hil_.sinkage_noise_m),
                                     hil_.sinkage_noise_m);
}

body_rate_t InputEmulator::body_rate(const Simulation& sim, std::int64_t utime) {
  const ChassisState c = sim.chassis();
  const double sigma = hil_.gyro_noise_rad_s;
  const auto gyro = [&](int axis) {
    const double noise = sigma > 0.0 ? sigma * normal_(gyro_rng_) : 0.0;
    return c.omega_0_rad_s.dot(c.R_0c.col(axis)) + noise;
  };
  // B's x forward, y left, z up: a positive rate about y is the nose going down, as attitude_t's pitch.
  const double roll = gyro(0), pitch = gyro(1), yaw = gyro(2);
  return lcm_inputs::body_rate_message(utime, roll, pitch, yaw, sigma);
}

template <typename Message>
void InputEmulator::write(lcm::LogFile* log, const char* channel, const Message& message, std::int64_t utime) {
  const int size = message.getEncodedSize();
  if (message.encode(buffer_.data(), 0, size) != size) {
    ++write_failures_;
    return;
  }
  lcm::LogEvent e;
  e.eventnum = static_cast<std::int64_t>(events_written_);
  e.timestamp = utime;
  e.channel = channel;
  e.datalen = size;
  e.data = buffer_.data();
  if (log->writeEvent(&e) != 0) {
    ++write_failures_;
    return;
  }
  ++events_written_;
}

void InputEmulator::step(const Simulation& sim, double bus_time_s, lcm::LogFile* log) {
  if (!started_) {
    start_s_ = bus_time_s;
    started_ = true;
  }
  const double period_s = 1.0 / hil_.inputs_hz;
  // Counting ticks rather than adding periods keeps a long run free of drift.
  while (due_at_step(start_s_ + static_cast<double>(ticks_) * period_s, bus_time_s, sim.spec().timestep_s)) {
    ++ticks_;
    const std::int64_t utime = lcm_inputs::s_to_utime(bus_time_s);
    write(log, channel::kGroundSpeed, ground_speed(sim, utime), utime);
    if (hil_.load_sensor) write(log, channel::kWheelLoad, wheel_load(sim, utime), utime);
    if (hil_.body_rate_sensor) write(log, channel::kBodyRate, body_rate(sim, utime), utime);
    if (!hil_.sinkage_sensor) continue;
    for (std::size_t i = 0; i < num_wheels_; ++i) {
      write(log, channel::kSinkage, sinkage(sim, static_cast<int>(i), utime), utime);
    }
  }
}

}  // namespace wtim::vehicle
