#include "wtim/plant/drive_profile.h"

#include <cmath>

namespace wtim::plant {

double sweep_slip(const DriveProfile& drive, double sweep_phase, double time_s) {
  const double cycles = time_s / drive.sweep_period_s + sweep_phase;
  const double u = cycles - std::floor(cycles);  // [0, 1) through one period
  const double up_down = u < 0.5 ? 2.0 * u : 2.0 - 2.0 * u;
  return drive.slip_min + (drive.slip_max - drive.slip_min) * up_down;
}

double wheel_speed_for_slip_rad_s(double slip, double speed_m_s, double radius_m) {
  const double rim_m_s = slip >= 0.0 ? speed_m_s / (1.0 - slip) : speed_m_s * (1.0 + slip);
  return rim_m_s / radius_m;
}

WheelMotion wheel_motion(const DriveProfile& drive, double sweep_phase, double radius_m, SlipDefinition definition,
                         double time_s) {
  WheelMotion m;
  m.slip = sweep_slip(drive, sweep_phase, time_s);
  m.slip_angle_rad = drive.slip_angle_rad;
  m.v_x_m_s = drive.ground_speed_m_s * std::cos(m.slip_angle_rad);
  m.v_y_m_s = -drive.ground_speed_m_s * std::sin(m.slip_angle_rad);
  const double slip_speed_m_s = definition == SlipDefinition::kTotalSpeed ? drive.ground_speed_m_s : m.v_x_m_s;
  m.wheel_speed_rad_s = wheel_speed_for_slip_rad_s(m.slip, slip_speed_m_s, radius_m);
  return m;
}

}  // namespace wtim::plant
