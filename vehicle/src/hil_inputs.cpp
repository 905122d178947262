#include "wtim/vehicle/hil_inputs.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wtim/node/channels.h"
#include "wtim/node/robot_inputs.h"

namespace wtim::vehicle {

namespace {
/// The noise streams of the drives and of these sensors must differ.
constexpr std::uint64_t kSeedOffset = 0x9E3779B97F4A7C15ULL;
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
    : hil_(hil), num_wheels_(num_wheels), rng_(hil.seed ^ kSeedOffset) {
  if (num_wheels > static_cast<std::size_t>(ground_speed_t::MAX_WHEELS)) {
    throw std::runtime_error("hil: at most " + std::to_string(ground_speed_t::MAX_WHEELS) + " wheels, not " +
                             std::to_string(num_wheels));
  }
  const ground_speed_t g{};
  const wheel_load_t l{};
  const sinkage_t s{};
  buffer_.resize(static_cast<std::size_t>(std::max({g.getEncodedSize(), l.getEncodedSize(), s.getEncodedSize()})));
}

ground_speed_t InputEmulator::ground_speed(const Simulation& sim, std::int64_t utime) {
  const ChassisState c = sim.chassis();
  ground_speed_t m{};
  m.utime = utime;
  m.source = ground_speed_t::SOURCE_PER_WHEEL;
  m.v_x_m_s = c.velocity_m_s.dot(c.R_0c.col(0)) + noise(hil_.ground_speed_noise_m_s);
  m.v_y_m_s = c.velocity_m_s.dot(c.R_0c.col(1)) + noise(hil_.ground_speed_noise_m_s);
  m.yaw_rate_rad_s = c.omega_rad_s.dot(c.R_0c.col(2));
  m.sigma_m_s = hil_.ground_speed_noise_m_s > 0.0 ? hil_.ground_speed_noise_m_s : -1.0;
  m.num_wheels = static_cast<std::int8_t>(num_wheels_);
  for (std::size_t i = 0; i < num_wheels_; ++i) {
    const HeadingVelocity v = heading_velocity(sim, static_cast<int>(i));
    m.wheel_v_x_m_s[i] = v.v_x_m_s + noise(hil_.ground_speed_noise_m_s);
    m.wheel_v_y_m_s[i] = v.v_y_m_s + noise(hil_.ground_speed_noise_m_s);
    m.wheel_valid[i] = true;
  }
  return m;
}

wheel_load_t InputEmulator::wheel_load(const Simulation& sim, std::int64_t utime) {
  wheel_load_t m{};
  m.utime = utime;
  m.num_wheels = static_cast<std::int8_t>(num_wheels_);
  for (std::size_t i = 0; i < num_wheels_; ++i) {
    // A load cell cannot read below zero: the noise is clipped there.
    m.normal_load_N[i] = std::max(normal_load_N(sim, static_cast<int>(i)) + noise(hil_.load_noise_N), 0.0);
    m.sigma_N[i] = hil_.load_noise_N > 0.0 ? hil_.load_noise_N : -1.0;
    m.valid[i] = true;
  }
  return m;
}

sinkage_t InputEmulator::sinkage(const Simulation& sim, int wheel, std::int64_t utime) {
  sinkage_t m{};
  m.utime = utime;
  m.wheel_index = static_cast<std::int8_t>(wheel);
  m.sinkage_m = sim.wheel(wheel).model.sinkage_m + noise(hil_.sinkage_noise_m);
  m.sigma_m = hil_.sinkage_noise_m > 0.0 ? hil_.sinkage_noise_m : -1.0;
  return m;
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
  while (start_s_ + static_cast<double>(ticks_) * period_s <= bus_time_s) {
    ++ticks_;
    const std::int64_t utime = node::s_to_utime(bus_time_s);
    write(log, node::channel::kGroundSpeed, ground_speed(sim, utime), utime);
    if (hil_.load_sensor) write(log, node::channel::kWheelLoad, wheel_load(sim, utime), utime);
    if (!hil_.sinkage_sensor) continue;
    for (std::size_t i = 0; i < num_wheels_; ++i) {
      write(log, node::channel::kSinkage, sinkage(sim, static_cast<int>(i), utime), utime);
    }
  }
}

}  // namespace wtim::vehicle
