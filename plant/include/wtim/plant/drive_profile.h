// The drive profile as wheel motion: the slip of each wheel's triangle sweep
// at a time, and the wheel speed that gives that slip at the ground speed, in
// firmware_lib's kinematics conventions (single_wheel_state, slip_from_speeds).
#pragma once

#include "wtim/params.h"
#include "wtim/plant/plant_config.h"

namespace wtim::plant {

/// The motion of one wheel centre in its heading frame (x forward, y left).
struct WheelMotion {
  double slip = 0.0;               ///< [-] eq 20
  double slip_angle_rad = 0.0;     ///< [rad] beta
  double v_x_m_s = 0.0;            ///< [m/s] v cos(beta)
  double v_y_m_s = 0.0;            ///< [m/s] -v sin(beta)
  double wheel_speed_rad_s = 0.0;  ///< [rad/s] omega
};

/// Triangle wave: slip_min at phase 0, slip_max half a period later.
double sweep_slip(const DriveProfile& drive, double sweep_phase, double time_s);

/// Wheel speed for a slip at the given speed over ground: driving (s >= 0)
/// r omega = u / (1 - s), skid r omega = u (1 + s), with u = v_x
/// (longitudinal slip) or |v| (total-speed slip).  The inverse of
/// slip_from_speeds.
double wheel_speed_for_slip_rad_s(double slip, double speed_m_s, double radius_m);

/// The motion of a wheel at `time_s` [s since the start] of the profile.
WheelMotion wheel_motion(const DriveProfile& drive, double sweep_phase, double radius_m, SlipDefinition definition,
                         double time_s);

}  // namespace wtim::plant
