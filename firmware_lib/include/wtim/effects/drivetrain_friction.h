// Drivetrain friction: the motor's torque sensor (or current) sees the soil's
// torque plus gearbox and bearing losses.  A measurement-model effect: it
// changes what the torque channel reads, not the wheel-soil wrench.
#pragma once

#include "wtim/effects/effect.h"
#include "wtim/scalar_math.h"

namespace wtim {

struct DrivetrainFriction : EffectBase {
  static constexpr const char* kName = "drivetrain_friction";
  static constexpr ActsOn kActsOn = ActsOn::kMeasurement;
  static constexpr const char* kDescription =
      "measured torque = soil torque + T_c sgn(omega) + b_v omega: Coulomb and viscous drivetrain loss";
  static constexpr const char* kSource = "Coulomb plus viscous friction, e.g. Armstrong-Helouvry (1991)";
  static constexpr std::array<EffectParam, 2> kParams = {{
      // A loss opposes the motion: a negative T_c or b_v fits a sign or
      // offset error of the torque sensor, not friction.
      {"effects.drivetrain_friction.coulomb_Nm", "N m", 1.0, 0.0, {-50.0, 50.0}, {0.0, 50.0}, {1.0, 1.0},
       kNoAccuracyTarget},  // T_c
      {"effects.drivetrain_friction.viscous_Nm_s", "N m s", 1.0, 0.0, {-50.0, 50.0}, {0.0, 50.0}, {1.0, 1.0},
       kNoAccuracyTarget},  // b_v
  }};

  template <typename T>
  static void adjust_measurement(const T* q, const MeasurementContext<T>& ctx, ChannelPrediction<T>* m) {
    m->torque_Nm += q[0] * sign_of(ctx.wheel_speed_rad_s) + q[1] * ctx.wheel_speed_rad_s;
  }
};

}  // namespace wtim
