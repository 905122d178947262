// Front bulldozing: the soil pushed ahead of a sinking wheel resists its
// motion.  Bekker's bulldozing resistance in Wong's form,
//   R_b = b (0.67 c h K_pc + 0.5 h^2 gamma K_pgamma),
//   K_pc = (N_c - tan phi) cos^2 phi,  K_pgamma = (2 N_gamma / tan phi + 1) cos^2 phi,
// with Terzaghi's bearing factors N_q = e^(pi tan phi) tan^2(45 deg + phi/2),
// N_c = (N_q - 1) / tan phi, N_gamma = 2 (N_q + 1) tan phi (Vesic's form).
// It acts as a normal pressure on the rim, so it passes through the axle: a
// drawbar-pull loss with no torque.  `scale` lets a fit size it.
#pragma once

#include <cmath>

#include "wtim/effects/effect.h"
#include "wtim/scalar_math.h"

namespace wtim {

struct FrontBulldozing : EffectBase {
  static constexpr const char* kName = "front_bulldozing";
  static constexpr ActsOn kActsOn = ActsOn::kWrench;
  static constexpr const char* kDescription =
      "bulldozing resistance of the soil pushed ahead of the wheel, R_b = b (0.67 c h K_pc + 0.5 h^2 gamma K_pg)";
  static constexpr const char* kSource = "M. G. Bekker (1956); J. Y. Wong, Theory of Ground Vehicles, 4th ed., ch. 2";
  static constexpr std::array<EffectParam, 1> kParams = {{
      // Plausible within a factor 5 of Bekker's force.
      {"effects.front_bulldozing.scale", "-", 1.0, 1.0, {0.0, 20.0}, {0.0, 5.0}, {1.0, 1.0}, kNoAccuracyTarget},
  }};

  template <typename T>
  static T resistance_N(const WrenchContext<T>& c) {
    using std::cos;
    using std::exp;
    using std::tan;
    const T tan_phi = tan(c.friction_angle_rad);
    const T cos2 = square(cos(c.friction_angle_rad));
    const T n_q = exp(T(kPi) * tan_phi) * square(tan(T(kPi / 4) + c.friction_angle_rad / T(2)));
    const T n_c = (n_q - T(1)) / tan_phi;
    const T n_gamma = T(2) * (n_q + T(1)) * tan_phi;
    const T k_pc = (n_c - tan_phi) * cos2;
    const T k_pg = (T(2) * n_gamma / tan_phi + T(1)) * cos2;
    const T h = c.sinkage_m > 0.0 ? c.sinkage_m : zero_like(c.sinkage_m);
    return c.width_m * (T(0.67) * c.cohesion_Pa * h * k_pc + T(0.5) * h * h * c.unit_weight_N_m3 * k_pg);
  }

  template <typename T>
  static void add_wrench(const T* q, const WrenchContext<T>& c, Wrench<T>* w) {
    w->force_N.x() -= q[0] * resistance_N(c);
  }
};

}  // namespace wtim
