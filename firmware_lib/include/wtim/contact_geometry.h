// Eq 10-12, 19 and 28-32: sinkage and contact angles of the section of the
// wheel at axle coordinate y.
#pragma once

#include <cmath>

#include "wtim/contact_state.h"
#include "wtim/effects/apply.h"
#include "wtim/params.h"
#include "wtim/scalar_math.h"

namespace wtim {

template <typename T>
struct SectionGeometry {
  T sinkage_m;             ///< h_f(y), eq 10
  T theta_f_rad;           ///< entry angle of the tip circle, eq 11 / 28
  T theta_r_rad;           ///< exit angle shared by both circles, eq 12 / 30 / 32
  T theta_m_rad;           ///< angle of maximal normal stress, eq 19, clamped to [theta_r, theta_f]
  T theta_fca_rad;         ///< entry angle of the concave circle (grousers), eq 29; 0 without contact
  T theta_mca_rad;         ///< theta_m of the concave circle
  Angle<T> entry;          ///< theta_f with its cosine and sine
  Angle<T> entry_concave;  ///< theta_fca with its cosine and sine
};

/// Eq 10 as a line in y: h_f(y) = h_0 - y tan(alpha), h_0 = r - d / cos(alpha),
/// on the contact surface: a contact-geometry effect (a rut) lowers that
/// surface by surface_depth_m below the reference surface d is measured from.
template <typename T>
struct GroundLine {
  T centre_sinkage_m;           ///< h_f(0), on the contact surface
  T tan_tilt;                   ///< tan(alpha)
  T surface_depth_m = T(0);     ///< contact surface below the reference surface

  T sinkage_at(const T& y_m) const { return centre_sinkage_m - y_m * tan_tilt; }
};

template <typename T>
GroundLine<T> ground_line(const T& radius_m, const ContactState<T>& s) {
  using std::cos;
  using std::tan;
  return GroundLine<T>{radius_m - s.centre_distance_m / cos(s.tilt_rad), tan(s.tilt_rad)};
}

/// The ground line on the contact surface, after the contact-geometry effects.
template <typename T>
GroundLine<T> contact_ground_line(const Params<T>& p, const ModelOptions& opt, const ContactState<T>& s,
                                  const T& slip) {
  GroundLine<T> g = ground_line(p.radius_m(), s);
  g.surface_depth_m = contact_surface(p, opt, slip).depth_m;
  g.centre_sinkage_m -= g.surface_depth_m;
  return g;
}

/// Eq 10: h_f(y) = r - d / cos(alpha) - y tan(alpha), on the reference surface.
template <typename T>
T section_sinkage(const T& radius_m, const ContactState<T>& s, const T& y_m) {
  return ground_line(radius_m, s).sinkage_at(y_m);
}

/// Eq 31, used as printed: lambda = (l0 + l1 s)(k_c/b + k_phi)(r - d)^(n-1) / k_phi.
/// It is dimensionless only for n = 1 (ERRATA eq 31).
template <typename T>
T rut_ratio(const Params<T>& p, const T& centre_sinkage_m, const T& slip) {
  const T modulus = p.k_c() / p.width_m() + p.k_phi();
  return (p[Param::kRutLambda0] + p[Param::kRutLambda1] * slip) * modulus *
         pow_nonneg(centre_sinkage_m, p.sinkage_exponent() - T(1)) / p.k_phi();
}

/// theta_m = (a0 + a1 s) theta_f (eq 19), clamped to [theta_r, theta_f] so
/// that the rear region of eq 18 never inverts (ERRATA: locked wheel).
template <typename T>
T max_stress_angle(const Params<T>& p, const T& slip, const T& theta_f, const T& theta_r) {
  const T theta_m = (p[Param::kThetaMA0] + p[Param::kThetaMA1] * slip) * theta_f;
  return clamp(theta_m, theta_r, theta_f);
}

template <typename T>
SectionGeometry<T> section_geometry(const Params<T>& p, const ModelOptions& opt, const GroundLine<T>& ground,
                                    const T& centre_distance_m, const T& y_m, const T& slip) {
  const T r = p.radius_m();
  SectionGeometry<T> g;
  g.sinkage_m = ground.sinkage_at(y_m);
  g.theta_f_rad = safe_acos(T(1) - g.sinkage_m / r);
  if (opt.exit_angle == ExitAngleLaw::kRutRatio) {
    const T lambda = rut_ratio(p, T(r - centre_distance_m - ground.surface_depth_m), slip);
    g.theta_r_rad = -safe_acos(T(1) - lambda * g.sinkage_m / r);  // eq 12
  } else {
    g.theta_r_rad = (p[Param::kExitB0] + p[Param::kExitB1] * slip) * g.theta_f_rad;  // eq 32
  }
  g.theta_r_rad = clamp(g.theta_r_rad, T(-kPi / 2), g.theta_f_rad);
  g.theta_m_rad = max_stress_angle(p, slip, g.theta_f_rad, g.theta_r_rad);

  // Eq 29 in the corrected form cos^-1((r - h_f)/(r - h_g)) (ERRATA), written
  // as 1 - (h_f - h_g)/(r - h_g) so that h_g = 0 gives bit for bit eq 11.
  const T h_g = p.grouser_height_m();
  if (g.sinkage_m > h_g) {
    g.theta_fca_rad = safe_acos(T(1) - (g.sinkage_m - h_g) / (r - h_g));
    g.theta_mca_rad = max_stress_angle(p, slip, g.theta_fca_rad, g.theta_r_rad);
  } else {
    g.theta_fca_rad = zero_like(g.theta_f_rad);
    g.theta_mca_rad = g.theta_fca_rad;
  }
  g.entry = make_angle(g.theta_f_rad);
  g.entry_concave = make_angle(g.theta_fca_rad);
  return g;
}

template <typename T>
SectionGeometry<T> section_geometry(const Params<T>& p, const ModelOptions& opt, const ContactState<T>& s, const T& y_m,
                                    const T& slip) {
  return section_geometry(p, opt, contact_ground_line(p, opt, s, slip), s.centre_distance_m, y_m, slip);
}

}  // namespace wtim
