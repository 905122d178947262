// Eq 16-18 and 33 (normal stress) and eq 21-27 (shear stress) at one point of
// the wheel-soil interface.
#pragma once

#include <cmath>

#include "wtim/contact_geometry.h"
#include "wtim/effects/apply.h"
#include "wtim/kinematics.h"
#include "wtim/params.h"
#include "wtim/scalar_math.h"

namespace wtim {

/// Below this fraction of the wheel's speed scale a point does not slide: eq
/// 25's direction is 0/0 there, and the shear is taken as zero.
inline constexpr double kNoSlidingSpeedRatio = 1e-12;

/// Per-evaluation constants of the stress laws, computed once per wrench.
template <typename T>
struct StressLaw {
  PressureLaw pressure;
  ShearLaw shear;
  ShearDirection direction;
  bool grousers;
  T sinkage_exponent;          ///< n
  T c_sigma_tip;               ///< C_sigma on the tip circle (radius r), eq 17
  T c_sigma_concave;           ///< C_sigma on the concave circle (radius r - h_g)
  T cohesion_Pa;               ///< c
  T tan_phi;                   ///< tan(phi)
  T area_ratio;                ///< mu
  T shear_modulus_m;           ///< K (isotropic Janosi)
  T residual_ratio;            ///< K_r (Wong)
  T peak_displacement_m;       ///< K_w (isotropic Wong)
  T modulus_t_m, modulus_l_m;  ///< K_t, K_l (anisotropic Janosi) or K_wt, K_wl (anisotropic Wong)
  T speed_scale_m_s;           ///< |v| + |omega_y r|: scale for the zero-shear-velocity guard
  T slip;
  const Params<T>* params;     ///< the effects' parameters (and phi, c for their context)
  const ModelOptions* options;
  bool pointwise_effects;      ///< an enabled effect acts at each point (effects/apply.h)
};

/// Bekker's pressure-sinkage law under a plate of width b (the law eq 17
/// applies on the rim): p = (k_c / b + k_phi) z^n.  The soil tests fit it.
template <typename T>
T bekker_plate_pressure_Pa(const T& k_c, const T& k_phi, const T& n, const T& width_m, const T& sinkage_m) {
  return (k_c / width_m + k_phi) * pow_nonneg(sinkage_m, n);
}

/// C_sigma of eq 17 for a circle of radius `radius_m`.
template <typename T>
T pressure_coefficient(const Params<T>& p, PressureLaw law, const T& n, const T& radius_m) {
  const T b = p.width_m();
  if (law == PressureLaw::kReece) {
    return pow_nonneg(T(radius_m / b), n) *
           (p.cohesion_Pa() * p.k_c_reece() + p.unit_weight_N_m3() * b * p.k_phi_reece());
  }
  return pow_nonneg(radius_m, n) * (p.k_c() / b + p.k_phi());
}

/// `slip` enters through the normal-stress effects (effects/apply.h).
template <typename T>
StressLaw<T> make_stress_law(const Params<T>& p, const ModelOptions& opt, const T& speed_scale_m_s, const T& slip) {
  using std::tan;
  StressLaw<T> law;
  law.pressure = opt.pressure;
  law.shear = opt.shear;
  law.direction = opt.shear_direction;
  // With mu = 1 the concave circle carries no weight (eq 33): the wheel is a
  // smooth wheel of the tip radius, and is integrated exactly as one.
  law.grousers = p.has_grousers() && p.grouser_area_ratio() < 1.0;
  law.sinkage_exponent = effective_sinkage_exponent(p, opt, slip);
  law.c_sigma_tip = pressure_coefficient(p, opt.pressure, law.sinkage_exponent, p.radius_m());
  law.c_sigma_concave =
      pressure_coefficient(p, opt.pressure, law.sinkage_exponent, T(p.radius_m() - p.grouser_height_m()));
  law.cohesion_Pa = p.cohesion_Pa();
  law.tan_phi = tan(p.friction_angle_rad());
  law.area_ratio = p.grouser_area_ratio();
  law.shear_modulus_m = p.shear_modulus_m();
  law.residual_ratio = p.residual_shear_ratio();
  law.peak_displacement_m = p.peak_shear_displacement_m();
  const bool wong = opt.shear == ShearLaw::kWong;
  law.modulus_t_m = wong ? p[Param::kPeakShearDisplacementTangential] : p[Param::kShearModulusTangential];
  law.modulus_l_m = wong ? p[Param::kPeakShearDisplacementLateral] : p[Param::kShearModulusLateral];
  law.speed_scale_m_s = speed_scale_m_s;
  law.slip = slip;
  law.params = &p;
  law.options = &opt;
  law.pointwise_effects = any_pointwise_stress_effect(opt);
  return law;
}

/// Eq 16 with eq 18 on one circle: front region [theta_m, theta_f] and rear
/// region [theta_r, theta_m) mapped to the equivalent front angle theta_eq.
template <typename T>
T circle_normal_stress(const T& c_sigma, const T& n, const Angle<T>& theta, const Angle<T>& theta_f, const T& theta_m,
                       const T& theta_r) {
  using std::cos;
  if (theta.rad > theta_f.rad || theta.rad < theta_r) return zero_like(theta.rad);
  if (theta.rad >= theta_m) return c_sigma * pow_nonneg(T(theta.cos - theta_f.cos), n);
  const T theta_eq = theta_f.rad - (theta.rad - theta_r) / (theta_m - theta_r) * (theta_f.rad - theta_m);  // eq 18
  return c_sigma * pow_nonneg(T(cos(theta_eq) - theta_f.cos), n);
}

/// Eq 33: the equivalent normal stress of a lugged wheel; the smooth wheel's
/// eq 16 when there are no grousers.  sigma_ca lives on the concave circle
/// with its own entry angle and theta_m (ERRATA eq 33).  Written as
/// sigma_t + (1 - mu)(sigma_ca - sigma_t) so that h_g = 0 or mu = 1 give the
/// smooth wheel exactly.
template <typename T>
T equivalent_normal_stress(const StressLaw<T>& law, const SectionGeometry<T>& g, const Angle<T>& theta) {
  const T sigma_t =
      circle_normal_stress(law.c_sigma_tip, law.sinkage_exponent, theta, g.entry, g.theta_m_rad, g.theta_r_rad);
  if (!law.grousers) return sigma_t;
  if (theta.rad > g.theta_fca_rad) return law.area_ratio * sigma_t;
  const T sigma_ca = circle_normal_stress(law.c_sigma_concave, law.sinkage_exponent, theta, g.entry_concave,
                                          g.theta_mca_rad, g.theta_r_rad);
  return sigma_t + (T(1) - law.area_ratio) * (sigma_ca - sigma_t);
}

/// Eq 22: Janosi-Hanamoto, j >= 0.
template <typename T>
T janosi_shear(const T& tau_max, const T& j, const T& modulus_m) {
  using std::exp;
  return tau_max * (T(1) - exp(-j / modulus_m));
}

/// Eq 24 in Wong's form (ERRATA eq 24): the bracket is 1/(K_r (1 - 1/e)) - 1,
/// so that tau(K_w) = tau_max and tau(inf) = K_r tau_max.  j >= 0.
template <typename T>
T wong_shear(const T& tau_max, const T& j, const T& residual_ratio, const T& peak_m) {
  using std::exp;
  const T bracket = T(1) / (residual_ratio * T(1.0 - std::exp(-1.0))) - T(1);
  return tau_max * residual_ratio * (T(1) + bracket * exp(T(1) - j / peak_m)) * (T(1) - exp(-j / peak_m));
}

template <typename T>
T shear_law(const StressLaw<T>& law, const T& tau_max, const T& j, const T& modulus_m) {
  if (law.shear == ShearLaw::kWong) return wong_shear(tau_max, j, law.residual_ratio, modulus_m);
  return janosi_shear(tau_max, j, modulus_m);
}

/// Stresses on the wheel at one point of the cylinder, positive as in Fig 6:
/// tangential along +e_theta, lateral such that the force on the wheel is -y.
template <typename T>
struct SurfaceStress {
  T normal_Pa;
  T tangential_Pa;
  T lateral_Pa;
};

/// Unit shear direction opposite to the sliding velocity, or zero where the
/// wheel does not slide (eq 25's 0/0 at zero shear velocity).
template <typename T>
void shear_direction(const T& a, const T& b, const T& speed_scale, T* ua, T* ub) {
  const T norm = safe_hypot(a, b);
  if (!(value_of(norm) > kNoSlidingSpeedRatio * value_of(speed_scale))) {
    *ua = zero_like(a);
    *ub = zero_like(b);
    return;
  }
  *ua = a / norm;
  *ub = b / norm;
}

/// Eq 21-27: shear stress from the normal stress, the shear displacement and
/// the shear velocity at the point.
template <typename T>
void shear_stress(const StressLaw<T>& law, const T& sigma, const ShearDisplacement<T>& j, const ShearVelocity<T>& v,
                  T* tau_t, T* tau_l) {
  using std::abs;
  const T tau_max = law.cohesion_Pa + sigma * law.tan_phi;  // eq 23
  if (law.direction == ShearDirection::kAnisotropic) {      // eq 26-27
    *tau_t = sign_of(j.tangential_m) * shear_law(law, tau_max, T(abs(j.tangential_m)), law.modulus_t_m);
    *tau_l = sign_of(j.lateral_m) * shear_law(law, tau_max, T(abs(j.lateral_m)), law.modulus_l_m);
    return;
  }
  const T j_total = safe_hypot(j.tangential_m, j.lateral_m);  // eq 21
  const T modulus = law.shear == ShearLaw::kWong ? law.peak_displacement_m : law.shear_modulus_m;
  const T tau = shear_law(law, tau_max, j_total, modulus);
  T ut, ul;
  shear_direction(v.tangential_m_s, v.lateral_m_s, law.speed_scale_m_s, &ut, &ul);  // eq 25
  *tau_t = tau * ut;
  *tau_l = tau * ul;
}

/// What the stress effects see at P(y, theta).
template <typename T>
StressContext<T> stress_context(const StressLaw<T>& law, const SectionGeometry<T>& g, const T& radius_m,
                                const Angle<T>& theta) {
  return StressContext<T>{theta.rad, g.theta_f_rad, g.theta_r_rad,    g.sinkage_m,
                          radius_m,  law.slip,      law.cohesion_Pa, law.params->friction_angle_rad()};
}

/// All stresses at P(y, theta) on the cylinder of radius r, after the
/// normal- and shear-stress effects.
template <typename T>
SurfaceStress<T> cylinder_stress(const StressLaw<T>& law, const SectionGeometry<T>& g, const SectionMotion<T>& m,
                                 const T& radius_m, const Angle<T>& theta) {
  SurfaceStress<T> out;
  out.normal_Pa = equivalent_normal_stress(law, g, theta);
  const ShearVelocity<T> v = shear_velocity(m, radius_m, theta);
  const ShearDisplacement<T> j = shear_displacement(m, radius_m, theta, g.entry);
  // The context is built only when an effect reads it (per point it copies
  // eight Jets in every fit), and once for both appliers.
  if (!law.pointwise_effects) {
    shear_stress(law, out.normal_Pa, j, v, &out.tangential_Pa, &out.lateral_Pa);
    return out;
  }
  const StressContext<T> at = stress_context(law, g, radius_m, theta);
  apply_normal_stress_effects(*law.params, *law.options, at, &out.normal_Pa);
  shear_stress(law, out.normal_Pa, j, v, &out.tangential_Pa, &out.lateral_Pa);
  apply_shear_stress_effects(*law.params, *law.options, at, out.normal_Pa, &out.tangential_Pa, &out.lateral_Pa);
  return out;
}

/// Eq 34-36 (as corrected in ERRATA): the wrench density per unit theta and y
/// of the stresses at P(y, theta).  tau_t enters x, z and M_y; tau_l enters F_y.
template <typename T>
Wrench<T> cylinder_wrench_density(const SurfaceStress<T>& st, const T& radius_m, const T& y_m, const Angle<T>& theta) {
  const T &c = theta.cos, &s = theta.sin;
  const T r = radius_m;
  Wrench<T> w;
  w.force_N = Vec3<T>(r * (-st.normal_Pa * s + st.tangential_Pa * c), -r * st.lateral_Pa,
                      r * (st.normal_Pa * c + st.tangential_Pa * s));
  const Vec3<T>& f = w.force_N;
  w.moment_Nm = Vec3<T>(y_m * f.z() + r * c * f.y(),   // M_x = int y dF_z - int (-r cos) dF_y
                        -r * r * st.tangential_Pa,     // M_y = -r^2 int tau_t
                        r * s * f.y() - y_m * f.x());  // M_z = int r sin dF_y - int y dF_x
  return w;
}

}  // namespace wtim
