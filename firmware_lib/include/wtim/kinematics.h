// Eq 13-15 and 20: shear rates, shear displacements and the slip ratio, in
// Sigma_2.  All functions take the wheel motion of a ContactState.
#pragma once

#include <cmath>

#include "wtim/contact_state.h"
#include "wtim/params.h"
#include "wtim/scalar_math.h"

namespace wtim {

/// Shear rates at P(y, theta) on a circle of radius `radius_m` (eq 14).
template <typename T>
struct ShearVelocity {
  T tangential_m_s;   ///< v_jt: wheel surface backward relative to the soil
  T lateral_m_s;      ///< v_jl: wheel surface toward +y relative to the soil
  T compression_m_s;  ///< v_jn
};

/// Shear displacements at P(y, theta) accumulated since entry at theta_f (eq 15).
template <typename T>
struct ShearDisplacement {
  T tangential_m;  ///< j_t
  T lateral_m;     ///< j_l
};

/// The part of the motion seen by the section at axle coordinate y.
template <typename T>
struct SectionMotion {
  T forward_m_s;   ///< A = v_x - omega_z y
  T vertical_m_s;  ///< B = v_z + omega_x y
  T lateral_m_s;   ///< v_y
  T omega_x, omega_y, omega_z;
};

template <typename T>
SectionMotion<T> section_motion(const ContactState<T>& s, const T& y_m) {
  const Vec3<T>& v = s.velocity_m_s;
  const Vec3<T>& w = s.angular_velocity_rad_s;
  return SectionMotion<T>{v.x() - w.z() * y_m, v.z() + w.x() * y_m, v.y(), w.x(), w.y(), w.z()};
}

/// Eq 14, on a circle of radius `radius_m` (r for the cylinder, r_s on a side wall).
template <typename T>
ShearVelocity<T> shear_velocity(const SectionMotion<T>& m, const T& radius_m, const Angle<T>& theta) {
  const T &c = theta.cos, &s = theta.sin;
  return ShearVelocity<T>{-m.vertical_m_s * s - m.forward_m_s * c + m.omega_y * radius_m,
                          m.lateral_m_s + m.omega_z * radius_m * s + m.omega_x * radius_m * c,
                          m.forward_m_s * s - m.vertical_m_s * c};
}

/// Below this spin rate (relative to the translation) the wheel is treated as
/// locked.  Eq 15 divides by omega_y: as omega_y -> 0 every point of the contact
/// has slid without bound, so the displacement saturates the shear law, which is
/// the physical limit of a sliding (locked) wheel.  The guard keeps it finite.
constexpr double kLockedSpinRatio = 1e-9;

template <typename T>
T guarded_spin(const SectionMotion<T>& m, const T& radius_m) {
  using std::abs;
  const T speed = abs(m.forward_m_s) + abs(m.lateral_m_s) + abs(m.vertical_m_s);
  const T floor = (T(kLockedSpinRatio) * speed + T(1e-12)) / radius_m;
  return m.omega_y > floor ? m.omega_y : floor;
}

/// Eq 15.  j_t(theta) times omega_y, i.e. the integral of v_jt over [theta, theta_f].
template <typename T>
T tangential_displacement_times_spin(const SectionMotion<T>& m, const T& radius_m, const Angle<T>& theta,
                                     const Angle<T>& theta_f) {
  return -m.forward_m_s * (theta_f.sin - theta.sin) + m.vertical_m_s * (theta_f.cos - theta.cos) +
         m.omega_y * radius_m * (theta_f.rad - theta.rad);
}

/// Eq 15.  j_l(theta) times omega_y, i.e. the integral of v_jl over [theta, theta_f].
template <typename T>
T lateral_displacement_times_spin(const SectionMotion<T>& m, const T& radius_m, const Angle<T>& theta,
                                  const Angle<T>& theta_f) {
  return m.lateral_m_s * (theta_f.rad - theta.rad) + m.omega_z * radius_m * (theta.cos - theta_f.cos) +
         m.omega_x * radius_m * (theta_f.sin - theta.sin);
}

/// Eq 15: shear displacements.
template <typename T>
ShearDisplacement<T> shear_displacement(const SectionMotion<T>& m, const T& radius_m, const Angle<T>& theta,
                                        const Angle<T>& theta_f) {
  const T spin = guarded_spin(m, radius_m);
  return ShearDisplacement<T>{tangential_displacement_times_spin(m, radius_m, theta, theta_f) / spin,
                              lateral_displacement_times_spin(m, radius_m, theta, theta_f) / spin};
}

/// In-plane displacement normal to the circle, the integral of v_jn over
/// [theta, theta_f] / omega_y.  Used for the side walls, where v_jn lies in the
/// wall's plane (our reading of "derived in a manner similar", eq 37-42).
template <typename T>
T radial_displacement(const SectionMotion<T>& m, const T& radius_m, const Angle<T>& theta, const Angle<T>& theta_f) {
  const T spin = guarded_spin(m, radius_m);
  return (m.forward_m_s * (theta.cos - theta_f.cos) - m.vertical_m_s * (theta_f.sin - theta.sin)) / spin;
}

/// Eq 20 from measured speeds: the rim speed omega r against the speed over
/// ground.  Driving (|r omega| >= |v|) divides by the rim speed, skid by the
/// ground speed, so the result stays in [-1, 1] for speeds of one sign.
template <typename T>
T slip_from_speeds(const T& omega_rad_s, const T& ground_speed_m_s, const T& radius_m) {
  using std::abs;
  const T rim = omega_rad_s * radius_m;
  if (abs(rim) >= abs(ground_speed_m_s) && abs(rim) > 0.0) return (rim - ground_speed_m_s) / rim;
  if (abs(ground_speed_m_s) > 0.0) return (rim - ground_speed_m_s) / ground_speed_m_s;
  return T(0);
}

/// The slip angle beta of a wheel whose centre moves at (v_x, v_y) in its own
/// heading frame (x forward, y left): v_y = -v_x tan(beta), as in
/// single_wheel_state.  Zero for a wheel at rest.
template <typename T>
T slip_angle_from_velocity(const T& v_x_m_s, const T& v_y_m_s) {
  using std::abs;
  using std::atan2;
  if (abs(v_x_m_s) + abs(v_y_m_s) == 0.0) return T(0);
  return atan2(-v_y_m_s, abs(v_x_m_s));
}

/// Eq 20, for driving and skid.  `radius_m` is the shear (grouser-tip) radius.
/// With SlipDefinition::kTotalSpeed the translation speed is |(v_x, v_y)|, as
/// some test rigs report slip.  A wheel at rest has slip 0.
template <typename T>
T slip_ratio(const ContactState<T>& s, const T& radius_m, SlipDefinition definition) {
  const T speed = definition == SlipDefinition::kTotalSpeed ? safe_hypot(s.velocity_m_s.x(), s.velocity_m_s.y())
                                                            : s.velocity_m_s.x();
  return slip_from_speeds(s.angular_velocity_rad_s.y(), speed, radius_m);
}

/// Nominal translation speed of the single-wheel cases [m/s].  The quasi-static
/// model depends only on ratios of speeds, so any positive value gives the
/// same wrench (a test checks this invariance).
constexpr double kNominalSpeed_m_s = 0.1;

/// The single-wheel test-bed motion of the CLI and the fits: flat ground,
/// sinkage h at the centre, slip s in [-1, 1], slip angle beta.  Driving:
/// r omega = V, v_x = (1 - s) V.  Skid: v_x = V, r omega = (1 + s) V.
/// Longitudinal slip uses v_x and v_y = -v_x tan(beta); total-speed slip uses
/// |v| with v_x = |v| cos(beta), v_y = -|v| sin(beta).
template <typename T>
ContactState<T> single_wheel_state(const T& radius_m, const T& sinkage_m, const T& slip, const T& slip_angle_rad,
                                   SlipDefinition definition) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T V(kNominalSpeed_m_s);
  const bool driving = slip >= 0.0;
  const T rim = driving ? V : (T(1) + slip) * V;
  const T speed = driving ? (T(1) - slip) * V : V;
  ContactState<T> s;
  if (definition == SlipDefinition::kTotalSpeed) {
    s.velocity_m_s = Vec3<T>(speed * cos(slip_angle_rad), -speed * sin(slip_angle_rad), T(0));
  } else {
    s.velocity_m_s = Vec3<T>(speed, -speed * tan(slip_angle_rad), T(0));
  }
  s.angular_velocity_rad_s = Vec3<T>(T(0), rim / radius_m, T(0));
  s.centre_distance_m = radius_m - sinkage_m;
  s.tilt_rad = T(0);
  s.gravity_z2 = T(1);
  return s;
}

}  // namespace wtim
