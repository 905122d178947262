#include "wtim/sim/plant_messages.h"

namespace wtim::sim {

PlantMessages plant_messages(const plant::RobotInputs& in, const plant::PlantConfig& config) {
  const std::int64_t utime = lcm_inputs::s_to_utime(in.time_s);
  PlantMessages out;
  std::vector<lcm_inputs::WheelVelocity> speeds;
  for (std::size_t i = 0; i < in.num_wheels; ++i) {
    const plant::WheelInputs& w = in.wheels[i];
    const std::size_t index = config.wheels[i].wheel_index;
    speeds.push_back({index, w.v_x_m_s, w.v_y_m_s, w.speed_valid});
    if (w.drawbar_valid) {
      out.drawbar.push_back(lcm_inputs::drawbar_message(utime, index, w.drawbar_N, w.lateral_N, in.drawbar_sigma_N));
    }
    if (w.sinkage_valid) out.sinkage.push_back(lcm_inputs::sinkage_message(utime, index, w.sinkage_m, in.sinkage_sigma_m));
  }
  out.ground_speed = lcm_inputs::ground_speed_message(utime, in.v_x_m_s, in.v_y_m_s, 0.0, in.speed_sigma_m_s, speeds);
  return out;
}

}  // namespace wtim::sim
