#include "lcm_inputs.h"

#include <cmath>

namespace wtim::plant_tool {

namespace {
std::int64_t utime_of(double time_s) { return std::llround(time_s * 1e6); }

void count(int status, std::uint64_t* ok, std::uint64_t* failures) { ++(status == 0 ? *ok : *failures); }
}  // namespace

wtim::ground_speed_t ground_speed_message(const plant::RobotInputs& in) {
  wtim::ground_speed_t msg{};
  msg.utime = utime_of(in.time_s);
  msg.source = wtim::ground_speed_t::SOURCE_PER_WHEEL;
  msg.v_x_m_s = in.v_x_m_s;
  msg.v_y_m_s = in.v_y_m_s;
  msg.yaw_rate_rad_s = 0.0;
  msg.sigma_m_s = in.speed_sigma_m_s > 0.0 ? in.speed_sigma_m_s : -1.0;
  msg.num_wheels = static_cast<std::int8_t>(in.num_wheels);
  for (std::size_t i = 0; i < in.num_wheels; ++i) {
    msg.wheel_v_x_m_s[i] = in.wheels[i].v_x_m_s;
    msg.wheel_v_y_m_s[i] = in.wheels[i].v_y_m_s;
    msg.wheel_valid[i] = in.wheels[i].speed_valid;
  }
  return msg;
}

wtim::drawbar_t drawbar_message(const plant::RobotInputs& in, std::size_t wheel, std::uint8_t wheel_index) {
  wtim::drawbar_t msg{};
  msg.utime = utime_of(in.time_s);
  msg.wheel_index = static_cast<std::int8_t>(wheel_index);
  msg.drawbar_pull_N = in.wheels[wheel].drawbar_N;
  msg.lateral_force_N = in.wheels[wheel].lateral_N;
  msg.sigma_N = in.drawbar_sigma_N > 0.0 ? in.drawbar_sigma_N : -1.0;
  return msg;
}

wtim::sinkage_t sinkage_message(const plant::RobotInputs& in, std::size_t wheel, std::uint8_t wheel_index) {
  wtim::sinkage_t msg{};
  msg.utime = utime_of(in.time_s);
  msg.wheel_index = static_cast<std::int8_t>(wheel_index);
  msg.sinkage_m = in.wheels[wheel].sinkage_m;
  msg.sigma_m = in.sinkage_sigma_m > 0.0 ? in.sinkage_sigma_m : -1.0;
  return msg;
}

void publish_inputs(lcm::LCM& lcm, const plant::RobotInputs& in, const plant::PlantConfig& config, PublishCounters* k) {
  const wtim::ground_speed_t speed = ground_speed_message(in);
  count(lcm.publish(kGroundSpeedChannel, &speed), &k->ground_speed, &k->failures);
  for (std::size_t i = 0; i < in.num_wheels; ++i) {
    const std::uint8_t index = config.wheels[i].wheel_index;
    if (in.wheels[i].drawbar_valid) {
      const wtim::drawbar_t drawbar = drawbar_message(in, i, index);
      count(lcm.publish(kDrawbarChannel, &drawbar), &k->drawbar, &k->failures);
    }
    if (in.wheels[i].sinkage_valid) {
      const wtim::sinkage_t sinkage = sinkage_message(in, i, index);
      count(lcm.publish(kSinkageChannel, &sinkage), &k->sinkage, &k->failures);
    }
  }
}

}  // namespace wtim::plant_tool
