// Trench bulldozing: at a large slip angle the wheel moves sideways through
// the soil, and its leading side face pushes the soil of its own trench like a
// bulldozer blade.  Pavlov and Johnson's side-face term for high slip angles:
//   F_y = scale sin(beta) |sin(beta)| integral_{theta_r}^{theta_f} R_b(h_b(theta)) r cos(theta) d theta,
// where r cos(theta) d theta = dx is the side face's length element, R_b is
// Wong's bulldozing resistance per unit length with the destructive angle
// X_c = 45 deg - phi/2,
//   R_b(h) = 1/2 gamma h^2 cot^2(X_c) (1 + 1/2 cot(X_c) tan(phi)) + 2 c h cot(X_c),
// and h_b(theta) is the depth of the rim below the trench surface, the chord
// from the entry point (at the surface) to the exit point:
//   h_b = r (cos theta - cos theta_f) - r (cos theta_r - cos theta_f) (sin theta_f - sin theta) / (sin theta_f - sin
//   theta_r).
// The factor sin(beta) |sin(beta)| is the source's: the side face presents a
// length |sin beta| of itself across the travel, and the resistance projects
// onto the axle with sin beta.  The force acts on the side face at x = r sin theta
// (its yaw moment M_z = x dF_y), a third of h_b above the rim (M_x; the
// gamma term dominates in sand).  `scale` lets a fit size it.
#pragma once

#include <cmath>

#include "wtim/effects/effect.h"
#include "wtim/gauss_legendre.h"
#include "wtim/scalar_math.h"

namespace wtim {

struct TrenchBulldozing : EffectBase {
  static constexpr const char* kName = "trench_bulldozing";
  static constexpr ActsOn kActsOn = ActsOn::kWrench;
  static constexpr const char* kDescription =
      "side-face bulldozing of the trench soil at high slip angle, F_y = sin(b)|sin(b)| int R_b(h_b) dx";
  static constexpr const char* kSource =
      "C. Pavlov and A. M. Johnson, a terramechanics model for high slip angle and skid (CMU, 2022); "
      "R_b with X_c = 45 deg - phi/2 after J. Y. Wong (2008)";
  static constexpr std::array<EffectParam, 1> kParams = {{
      // Plausible within a factor 5 of the source's force.
      {"effects.trench_bulldozing.scale", "-", 1.0, 1.0, {0.0, 20.0}, {0.0, 5.0}, {1.0, 1.0}, kNoAccuracyTarget},
  }};
  /// Nodes over [theta_r, theta_f]: R_b(h_b) is smooth there (h_b is a lens).
  static constexpr int kNodes = 8;

  /// Wong's bulldozing resistance per unit length of blade at depth h [N/m].
  template <typename T>
  static T resistance_per_length_N_m(const WrenchContext<T>& c, const T& h) {
    using std::tan;
    const T cot_xc = T(1) / tan(T(kPi / 4) - c.friction_angle_rad / T(2));
    return T(0.5) * c.unit_weight_N_m3 * h * h * cot_xc * cot_xc *
               (T(1) + T(0.5) * cot_xc * tan(c.friction_angle_rad)) +
           T(2) * c.cohesion_Pa * h * cot_xc;
  }

  template <typename T>
  static void add_wrench(const T* q, const WrenchContext<T>& c, Wrench<T>* w) {
    using std::abs;
    using std::cos;
    using std::sin;
    const T speed = safe_hypot(c.velocity_m_s.x(), c.velocity_m_s.y());
    if (!(value_of(speed) > 0.0) || !(value_of(c.sinkage_m) > 0.0)) return;
    const T sin_beta = -c.velocity_m_s.y() / speed;  // v_y = -v sin(beta)
    const T theta_f = safe_acos(T(1) - c.sinkage_m / c.radius_m);
    const T theta_r = c.theta_r_rad < theta_f ? c.theta_r_rad : theta_f;
    const T chord = sin(theta_f) - sin(theta_r);
    if (!(value_of(chord) > 0.0)) return;
    const T exit_depth = c.radius_m * (cos(theta_r) - cos(theta_f));
    const T half = (theta_f - theta_r) / T(2), mid = (theta_f + theta_r) / T(2);
    T fy = zero_like(speed), mx = zero_like(speed), mz = zero_like(speed);
    const GaussLegendreRule<kNodes>& rule = kGaussLegendre<kNodes>;
    for (int i = 0; i < kNodes; ++i) {
      const T th = mid + half * T(rule.nodes[static_cast<std::size_t>(i)]);
      const T depth = c.radius_m * (cos(th) - cos(theta_f)) - exit_depth * (sin(theta_f) - sin(th)) / chord;
      const T h_b = depth > 0.0 ? depth : zero_like(depth);  // rounding at the ends
      const T df = resistance_per_length_N_m(c, h_b) * c.radius_m * cos(th) * half *
                   T(rule.weights[static_cast<std::size_t>(i)]);
      fy += df;
      mz += c.radius_m * sin(th) * df;
      mx += (c.radius_m * cos(th) - h_b / T(3)) * df;  // lever below the centre; M_x = -p_z F_y
    }
    const T gain = q[0] * sin_beta * abs(sin_beta);
    w->force_N.y() += gain * fy;
    w->moment_Nm.x() += gain * mx;
    w->moment_Nm.z() += gain * mz;
  }
};

}  // namespace wtim
