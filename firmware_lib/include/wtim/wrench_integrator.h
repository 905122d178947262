// Eq 35-36 and 42: the soil wrench by 2-D integration over the contact patch
// on a fixed Gauss-Legendre grid.  Sizes are compile-time constants; nothing
// is allocated.  Theta is split at every stress kink (breakpoints.h) and y at
// the zero crossing of h_f(y) on tilted ground.
#pragma once

#include <cmath>

#include "wtim/breakpoints.h"
#include "wtim/contact_geometry.h"
#include "wtim/gauss_legendre.h"
#include "wtim/kinematics.h"
#include "wtim/sidewall.h"
#include "wtim/stress.h"

namespace wtim {

/// A piece of the integration range shorter than this (in rad or m) holds no
/// area: split points that coincide up to rounding.
inline constexpr double kEmptyPieceHalfWidth = 1e-14;

/// Everything the integrator needs that is constant over one evaluation.
template <typename T>
struct EvaluationContext {
  const Params<T>* params;
  const ModelOptions* options;
  const ContactState<T>* state;
  StressLaw<T> law;
  T slip;
  GroundLine<T> ground;       ///< eq 10, computed once
  SectionGeometry<T> centre;  ///< the section at y = 0, computed once (also an output)
};

/// Integrates f(x) over every piece of `splits` with an NT-point rule per piece.
template <int NT, typename T, int Capacity, typename F>
Wrench<T> integrate_pieces(const SplitPoints<T, Capacity>& splits, const F& density) {
  constexpr auto& rule = kGaussLegendre<NT>;
  Wrench<T> sum;
  for (int k = 0; k + 1 < splits.size(); ++k) {
    const T half = (splits[k + 1] - splits[k]) / T(2);
    if (!(value_of(half) > kEmptyPieceHalfWidth)) continue;
    const T mid = (splits[k + 1] + splits[k]) / T(2);
    for (int i = 0; i < NT; ++i) {
      const Wrench<T> w = density(T(mid + half * rule.nodes[i]));
      const T weight = half * rule.weights[i];
      sum.force_N += weight * w.force_N;
      sum.moment_Nm += weight * w.moment_Nm;
    }
  }
  return sum;
}

/// Eq 35-36 integrated over theta for the section at y: the wrench per unit width.
template <int NT, typename T>
Wrench<T> section_wrench(const EvaluationContext<T>& ctx, const T& y_m, const SectionGeometry<T>& geom) {
  const T r = ctx.params->radius_m();
  if (!(geom.sinkage_m > 0.0)) return Wrench<T>{};
  const SectionMotion<T> motion = section_motion(*ctx.state, y_m);
  const SectionSplits<T> splits = section_splits(geom, motion, r, ctx.law.grousers);
  return integrate_pieces<NT>(splits, [&](const T& theta_rad) {
    const Angle<T> theta = make_angle(theta_rad);
    return cylinder_wrench_density(cylinder_stress(ctx.law, geom, motion, r, theta), r, y_m, theta);
  });
}

/// On flat ground with omega_x = omega_z = 0 the integrand does not depend on
/// y, and one node at y = 0 with weight b is exact.
template <typename T>
bool section_independent_of_y(const ContactState<T>& s) {
  return value_of(s.tilt_rad) == 0.0 && value_of(s.angular_velocity_rad_s.x()) == 0.0 &&
         value_of(s.angular_velocity_rad_s.z()) == 0.0;
}

template <int NT, int NY, typename T>
Wrench<T> cylinder_wrench(const EvaluationContext<T>& ctx) {
  const T half_b = ctx.params->width_m() / T(2);
  if (section_independent_of_y(*ctx.state)) {
    Wrench<T> w = section_wrench<NT>(ctx, zero_like(half_b), ctx.centre);
    w.force_N *= T(2) * half_b;
    w.moment_Nm *= T(2) * half_b;
    return w;
  }
  SplitPoints<T, 3> y_splits(-half_b, half_b);
  if (value_of(ctx.ground.tan_tilt) != 0.0) {  // h_f(y0) = h_0 - y0 tan(alpha) = 0, eq 10
    y_splits.add(T(ctx.ground.centre_sinkage_m / ctx.ground.tan_tilt));
  }
  return integrate_pieces<NY>(y_splits, [&](const T& y) {
    return section_wrench<NT>(
        ctx, y, section_geometry(*ctx.params, *ctx.options, ctx.ground, ctx.state->centre_distance_m, y, ctx.slip));
  });
}

/// Eq 42 over one side wall: r - h_f <= r_s <= r, |theta| <= acos((r - h_f)/r_s).
template <int NT, int NY, typename T>
Wrench<T> sidewall_wrench(const EvaluationContext<T>& ctx, const T& y_m) {
  const Params<T>& p = *ctx.params;
  SideWall<T> wall{
      y_m, ctx.ground.sinkage_at(y_m), p.radius_m(), p.grouser_height_m(), p.grouser_area_ratio(), ctx.law.grousers};
  if (!(wall.sinkage_m > 0.0)) return Wrench<T>{};
  const PassivePressure<T> pp = passive_pressure(p, ctx.state->gravity_z2);
  const SectionMotion<T> motion = section_motion(*ctx.state, y_m);
  SplitPoints<T, 3> rs_splits(T(wall.radius_m - wall.sinkage_m), wall.radius_m);
  if (wall.grousers) rs_splits.add(T(wall.radius_m - wall.grouser_m));
  return integrate_pieces<NY>(rs_splits, [&](const T& r_s) {
    const Angle<T> entry = make_angle(safe_acos(T((wall.radius_m - wall.sinkage_m) / r_s)));  // eq 42
    SplitPoints<T, 8> theta_splits(-entry.rad, entry.rad);
    // Compression starts or stops where the wall's lateral speed changes sign.
    add_harmonic_roots(motion.lateral_m_s, T(motion.omega_x * r_s), T(motion.omega_z * r_s), &theta_splits);
    return integrate_pieces<NT>(theta_splits, [&](const T& theta) {
      return sidewall_wrench_density(ctx.law, pp, wall, motion, r_s, make_angle(theta), entry);
    });
  });
}

/// The whole soil wrench in Sigma_2: cylinder plus, if enabled, both side walls.
template <int NT, int NY, typename T>
Wrench<T> integrate_wrench(const EvaluationContext<T>& ctx) {
  Wrench<T> w = cylinder_wrench<NT, NY>(ctx);
  if (ctx.options->sidewalls) {
    const T half_b = ctx.params->width_m() / T(2);
    w += sidewall_wrench<NT, NY>(ctx, half_b);
    w += sidewall_wrench<NT, NY>(ctx, T(-half_b));
  }
  return w;
}

}  // namespace wtim
