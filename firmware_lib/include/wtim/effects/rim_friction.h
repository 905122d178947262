// Rim friction: a smooth rim transmits to the soil no more shear than the
// wheel-soil interface holds, |tau| <= sigma tan(delta), with delta the
// wheel-soil friction angle.  Below the soil's own strength c + sigma tan(phi)
// (eq 23) the soil shears; above it, a smooth rim slides on the soil first.
// Measured delta for steel or aluminium on dry sand lies near 20-30 deg,
// below the sand's phi of 30-40 deg: a smooth wheel pulls less than eq 23
// predicts.  With delta >= phi on a soil without cohesion nothing changes.
#pragma once

#include <cmath>

#include "wtim/effects/effect.h"
#include "wtim/scalar_math.h"

namespace wtim {

struct RimFriction : EffectBase {
  static constexpr const char* kName = "rim_friction";
  static constexpr ActsOn kActsOn = ActsOn::kShearStress;
  static constexpr const char* kDescription =
      "shear stress limited by the wheel-soil interface, |tau| <= sigma tan(delta): a smooth rim slides on the soil";
  static constexpr const char* kSource =
      "soil-metal friction of running gear, M. G. Bekker, Introduction to Terrain-Vehicle Systems (1969)";
  // The key is in degrees: the table's config_to_si converts it.
  static constexpr std::array<EffectParam, 1> kParams = {{
      {"effects.rim_friction.angle_deg", "deg", kDegToRad, 25.0 * kDegToRad,
       {1.0 * kDegToRad, 60.0 * kDegToRad}, {10.0 * kDegToRad, 45.0 * kDegToRad},
       {10.0 * kDegToRad, 0.0}, kNoAccuracyTarget},
  }};

  /// Scales (tau_t, tau_l) down to the interface's limit where it exceeds it;
  /// the direction of sliding is kept.
  template <typename T>
  static void adjust_shear_stress(const T* q, const StressContext<T>& /*at*/, const T& normal_Pa, T* tangential_Pa,
                                  T* lateral_Pa) {
    using std::tan;
    const T limit = (normal_Pa > 0.0 ? normal_Pa : zero_like(normal_Pa)) * tan(q[0]);
    const T magnitude = safe_hypot(*tangential_Pa, *lateral_Pa);
    if (!(magnitude > limit) || !(value_of(magnitude) > 0.0)) return;
    const T scale = limit / magnitude;
    *tangential_Pa *= scale;
    *lateral_Pa *= scale;
  }
};

}  // namespace wtim
