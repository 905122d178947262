// The converged reference of the fixed-grid evaluator: the same stress field
// (stress.h, sidewall.h) integrated by globally adaptive Gauss-Kronrod (7-15)
// quadrature, nested in y and theta, to a relative tolerance of 1e-8.
//
// It does not use the kink splitting of breakpoints.h nor the y collapse of
// the fixed grid, so it checks both.  Not for the real-time loop: it is
// thousands of times slower.  It allocates nothing (fixed interval pools).
// Written here rather than taken from Boost.Math because the integrand is a
// 6-vector (one adaptive mesh for the whole wrench) and firmware_lib depends
// on Eigen alone.
#pragma once

#include <array>
#include <cmath>

#include "wtim/equilibrium.h"
#include "wtim/evaluator.h"

namespace wtim {

using Wrench6 = Eigen::Matrix<double, 6, 1>;

inline Wrench6 to_vector(const Wrench<double>& w) {
  Wrench6 v;
  v << w.force_N, w.moment_Nm;
  return v;
}

inline Wrench<double> to_wrench(const Wrench6& v) { return Wrench<double>{v.head<3>(), v.tail<3>()}; }

namespace detail {
// Kronrod 15-point extension of the 7-point Gauss rule (abscissae on [0, 1]
// of the half interval, descending weight table as in QUADPACK's qk15).
inline constexpr std::array<double, 8> kXk = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                                              0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                                              0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                                              0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
inline constexpr std::array<double, 8> kWk = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                                              0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                                              0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                                              0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
inline constexpr std::array<double, 4> kWg = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                                              0.381830050505118944950369775488975, 0.417959183673469387755102040816327};
}  // namespace detail

/// One Gauss-Kronrod 7-15 panel: the 15-point estimate and |K15 - G7|.
template <typename F>
void kronrod_panel(const F& f, double a, double b, Wrench6* integral, double* error) {
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const Wrench6 fc = f(c);
  Wrench6 k = detail::kWk[7] * fc, g = detail::kWg[3] * fc;
  for (int j = 0; j < 7; ++j) {
    const double dx = h * detail::kXk[j];
    const Wrench6 sum = f(c - dx) + f(c + dx);
    k += detail::kWk[j] * sum;
    if (j % 2 == 1) g += detail::kWg[j / 2] * sum;
  }
  *integral = h * k;
  *error = (h * (k - g)).norm();
}

/// Globally adaptive integration of a wrench density over [a, b]: bisects
/// the panel with the largest error until the summed error is below
/// rel_tol * |integral| + abs_tol or the pool is used up.
template <int Capacity, typename F>
Wrench6 adaptive_integral(const F& f, double a, double b, double rel_tol, double abs_tol) {
  if (!(b > a)) return Wrench6::Zero();
  std::array<double, Capacity> lo{}, hi{}, err{};
  std::array<Wrench6, Capacity> val{};
  int n = 1;
  lo[0] = a;
  hi[0] = b;
  kronrod_panel(f, a, b, &val[0], &err[0]);
  for (;;) {
    Wrench6 total = Wrench6::Zero();
    double total_err = 0.0;
    int worst = 0;
    for (int i = 0; i < n; ++i) {
      total += val[i];
      total_err += err[i];
      if (err[i] > err[worst]) worst = i;
    }
    if (total_err <= rel_tol * total.norm() + abs_tol || n + 1 > Capacity) return total;
    const double mid = 0.5 * (lo[worst] + hi[worst]);
    if (!(mid > lo[worst] && mid < hi[worst])) return total;  // interval at machine resolution
    lo[n] = mid;
    hi[n] = hi[worst];
    hi[worst] = mid;
    kronrod_panel(f, lo[worst], hi[worst], &val[worst], &err[worst]);
    kronrod_panel(f, lo[n], hi[n], &val[n], &err[n]);
    ++n;
  }
}

/// The reference tolerance of the issue: converged to 1e-8 relative.
constexpr double kReferenceRelTol = 1e-8;

/// The reference wrench for contact state `s`: same validation and outputs as
/// `evaluate`, adaptive integration instead of the fixed grid.
inline Status evaluate_reference(const Params<double>& p, const ModelOptions& opt, const ContactState<double>& s,
                                 WheelOutput<double>* out) {
  // The fixed grid's evaluate() provides validation, slip and angles; the
  // wrench is then replaced by the adaptive integral.
  const Status st = evaluate(p, opt, s, out);
  if (!st.ok()) return st;
  const double r = p.radius_m(), half_b = p.width_m() / 2;
  const Vec3<double>& v = s.velocity_m_s;
  const double speed_scale =
      std::abs(v.x()) + std::abs(v.y()) + std::abs(v.z()) + std::abs(s.angular_velocity_rad_s.y() * r);
  const double slip = out->slip;
  const StressLaw<double> law = make_stress_law(p, opt, speed_scale, slip);
  const GroundLine<double> ground = contact_ground_line(p, opt, s, slip);
  const double force_scale = std::max(1e-12, out->wrench.force_N.norm() + out->wrench.moment_Nm.norm() / r);
  const double abs_tol = 1e-3 * kReferenceRelTol * force_scale;

  const auto section = [&](double y) -> Wrench6 {
    const SectionGeometry<double> g = section_geometry(p, opt, ground, s.centre_distance_m, y, slip);
    if (!(g.sinkage_m > 0.0)) return Wrench6::Zero();
    const SectionMotion<double> m = section_motion(s, y);
    return adaptive_integral<512>(
        [&](double th) {
          const Angle<double> theta = make_angle(th);
          return to_vector(cylinder_wrench_density(cylinder_stress(law, g, m, r, theta), r, y, theta));
        },
        g.theta_r_rad, g.theta_f_rad, 0.1 * kReferenceRelTol, abs_tol / p.width_m());
  };
  Wrench6 total = adaptive_integral<256>(section, -half_b, half_b, kReferenceRelTol, abs_tol);

  if (opt.sidewalls) {
    const PassivePressure<double> pp = passive_pressure(p, s.gravity_z2);
    for (double y : {half_b, -half_b}) {
      const SideWall<double> wall{
          y, ground.sinkage_at(y), r, p.grouser_height_m(), p.grouser_area_ratio(), law.grousers};
      if (!(wall.sinkage_m > 0.0)) continue;
      const SectionMotion<double> m = section_motion(s, y);
      total += adaptive_integral<256>(
          [&](double r_s) -> Wrench6 {
            const Angle<double> entry = make_angle(safe_acos((r - wall.sinkage_m) / r_s));
            return adaptive_integral<512>(
                [&](double th) {
                  return to_vector(sidewall_wrench_density(law, pp, wall, m, r_s, make_angle(th), entry));
                },
                -entry.rad, entry.rad, 0.1 * kReferenceRelTol, abs_tol / r);
          },
          r - wall.sinkage_m, r, kReferenceRelTol, abs_tol);
    }
  }
  out->wrench = to_wrench(total);
  add_effect_wrenches(
      p, opt, detail::wrench_context(p, ground.centre_sinkage_m, slip, s.velocity_m_s, out->theta_r_rad),
      &out->wrench);
  return Status::Ok();
}

/// The reference single-wheel case at a given sinkage (cf. evaluate_at_sinkage).
inline Status evaluate_reference_at_sinkage(const Params<double>& p, const ModelOptions& opt, double sinkage_m,
                                            double slip, double slip_angle_rad, WheelOutput<double>* out) {
  const Status st = evaluate_at_sinkage(p, opt, sinkage_m, slip, slip_angle_rad, out);
  if (!st.ok()) return st;
  return evaluate_reference(
      p, opt, single_wheel_state(p.radius_m(), sinkage_m, slip, slip_angle_rad, opt.slip_definition), out);
}

/// The reference as an evaluator for solve_equilibrium.
struct AdaptiveReferenceAtSinkage {
  Status operator()(const Params<double>& p, const ModelOptions& opt, double sinkage_m, double slip,
                    double slip_angle_rad, WheelOutput<double>* out) const {
    return evaluate_reference_at_sinkage(p, opt, sinkage_m, slip, slip_angle_rad, out);
  }
};

}  // namespace wtim
