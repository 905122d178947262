// The truth of one wheel at one instant: the soil's reaction from
// firmware_lib's load equilibrium, and what the drivetrain makes of it.
#pragma once

#include <cstdint>

#include "wtim/config/model_config.h"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/plant/drive_profile.h"
#include "wtim/status.h"

namespace wtim::plant {

/// ODrive AxisState values the plant reports in its heartbeat.
using drivers::odrive::kAxisStateClosedLoop;
using drivers::odrive::kAxisStateIdle;

struct WheelTruth {
  double time_s = 0.0;             ///< [s] same clock as the frame timestamps
  double slip = 0.0;               ///< [-]
  double slip_angle_rad = 0.0;     ///< [rad]
  double load_N = 0.0;             ///< [N] 0 when lifted
  double v_x_m_s = 0.0;            ///< [m/s] wheel centre, heading frame
  double v_y_m_s = 0.0;            ///< [m/s]
  double wheel_speed_rad_s = 0.0;  ///< [rad/s]
  double soil_torque_Nm = 0.0;     ///< [N.m] WheelOutput::torque_Nm(), 0 when lifted
  double wheel_torque_Nm = 0.0;    ///< [N.m] soil torque + drivetrain friction (what the motor delivers)
  double drawbar_N = 0.0;          ///< [N] F_x
  double lateral_N = 0.0;          ///< [N] F_y
  double sinkage_m = 0.0;          ///< [m]
  double motor_speed_rad_s = 0.0;  ///< [rad/s]
  double motor_torque_Nm = 0.0;    ///< [N.m]
  double motor_current_A = 0.0;    ///< [A] the true Iq (setpoint; measured adds noise)
  double position_rev = 0.0;       ///< [rev] motor side, since the last (re)boot
  int phase = 0;                   ///< index into the plant's schedule
  bool lifted = false;
  std::uint8_t axis_state = kAxisStateClosedLoop;
  Status status;  ///< the equilibrium's; on failure the last good contact is kept
};

/// The soil's reaction at a wheel, after the measurement-model effects.
struct SoilContact {
  double soil_torque_Nm = 0.0;   ///< [N.m] -M_y
  double wheel_torque_Nm = 0.0;  ///< [N.m] after drivetrain friction
  double drawbar_N = 0.0, lateral_N = 0.0, sinkage_m = 0.0;
};

/// Solves F_z = load at the motion's slip and slip angle (warm-started at
/// `warm_sinkage_m`, 0 for a cold start) and predicts the channels.
Status soil_contact(const ModelConfig& model, double load_N, const WheelMotion& motion, double warm_sinkage_m,
                    SoilContact* out);

/// A wheel in the air: no soil, only the drivetrain friction of `model`.
SoilContact lifted_contact(const ModelConfig& model, double wheel_speed_rad_s);

}  // namespace wtim::plant
