// Where the integrand of a section has kinks or jumps (ERRATA, numerical note).
// A Gauss rule converges slowly across a kink, so the theta range is split
// there and each smooth piece gets its own fixed rule.
#pragma once

#include <array>
#include <cmath>

#include "wtim/contact_geometry.h"
#include "wtim/kinematics.h"
#include "wtim/scalar_math.h"

namespace wtim {

/// Safeguarded Newton on a breakpoint stops when a step moves x by at most
/// this relative amount: a few ulps, the root's own rounding.
inline constexpr double kRootRelTol = 1e-15;
/// Iterations of the safeguarded Newton: bisection alone halves the bracket
/// 60 times, below double resolution on any bracket of the model.
inline constexpr int kRootMaxIterations = 60;

/// A fixed-capacity sorted set of split points in [lo, hi].
template <typename T, int Capacity>
class SplitPoints {
 public:
  SplitPoints(const T& lo, const T& hi) : size_(2) {
    points_[0] = lo;
    points_[1] = hi;
  }
  /// Adds x if it lies strictly inside (lo, hi) and there is room.  The
  /// capacity is sized for the worst case of breakpoints.h, so nothing is lost.
  void add(const T& x) {
    if (!(x > points_[0] && x < points_[size_ - 1]) || size_ >= Capacity) return;
    int i = size_ - 1;
    points_[size_] = points_[size_ - 1];
    while (i > 1 && points_[i - 1] > x) {
      points_[i] = points_[i - 1];
      --i;
    }
    points_[i] = x;
    ++size_;
  }
  int size() const { return size_; }
  const T& operator[](int i) const { return points_[i]; }

 private:
  std::array<T, Capacity> points_;
  int size_;
};

/// Roots in theta of  c0 + a cos(theta) + b sin(theta) = 0, i.e. of
/// c0 + R cos(theta - phi0) with R = |(a, b)|.
template <typename T, int Capacity>
void add_harmonic_roots(const T& c0, const T& a, const T& b, SplitPoints<T, Capacity>* out) {
  using std::atan2;
  const T R = safe_hypot(a, b);
  if (!(value_of(R) > 0.0)) return;
  const T ratio = -c0 / R;
  if (!(ratio > -1.0 && ratio < 1.0)) return;
  const T phi0 = atan2(b, a);
  const T half = safe_acos(ratio);
  out->add(phi0 + half);
  out->add(phi0 - half);
  out->add(phi0 + half - T(2 * kPi));
  out->add(phi0 - half + T(2 * kPi));
}

/// Root of a function g that is monotone on [a, b] with g(a) g(b) < 0, by a
/// safeguarded Newton iteration in double (bounded count), then one Newton step
/// in T so that the root carries its derivative (implicit function theorem).
template <typename T, typename G, typename DG>
bool monotone_root(const T& a, const T& b, const G& g, const DG& dg, T* root) {
  double lo = value_of(a), hi = value_of(b);
  double g_lo = value_of(g(T(lo)));
  const double g_hi = value_of(g(T(hi)));
  if (!(g_lo * g_hi < 0.0)) return false;
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < kRootMaxIterations; ++it) {
    const double gx = value_of(g(T(x)));
    if (gx == 0.0) break;
    if ((gx < 0.0) == (g_lo < 0.0)) {
      lo = x;
      g_lo = gx;
    } else {
      hi = x;
    }
    const double d = value_of(dg(T(x)));
    double next = d != 0.0 ? x - gx / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= kRootRelTol * (1.0 + std::abs(x))) {
      x = next;
      break;
    }
    x = next;
  }
  const T xt(x);
  const T d = dg(xt);
  *root = value_of(d) != 0.0 ? T(xt - g(xt) / d) : xt;
  return true;
}

/// Maximal number of split points of a section: both ends, theta_m, the two
/// grouser angles, two roots each of v_jt, v_jl, j_t and j_l, and slack.
constexpr int kMaxSplitPoints = 16;

template <typename T>
using SectionSplits = SplitPoints<T, kMaxSplitPoints>;

/// Roots of a shear-displacement component inside the pieces where it is
/// monotone (between roots of its rate).
template <typename T, typename G, typename DG>
void add_displacement_roots(const SectionSplits<T>& rate_roots, const G& g, const DG& dg, SectionSplits<T>* out) {
  for (int k = 0; k + 2 < rate_roots.size(); ++k) {  // pieces that do not end at theta_f
    T root;
    if (monotone_root(rate_roots[k], rate_roots[k + 1], g, dg, &root)) out->add(root);
  }
}

/// All kinks of the cylinder integrand of one section.
template <typename T>
SectionSplits<T> section_splits(const SectionGeometry<T>& geom, const SectionMotion<T>& m, const T& radius_m,
                                bool grousers) {
  using std::cos;
  using std::sin;
  SectionSplits<T> out(geom.theta_r_rad, geom.theta_f_rad);
  out.add(geom.theta_m_rad);
  if (grousers) {
    out.add(geom.theta_fca_rad);
    out.add(geom.theta_mca_rad);
  }
  // v_jt = omega_y r - A cos - B sin, and v_jl = v_y + omega_x r cos + omega_z r sin (eq 14).
  SectionSplits<T> vt_roots(geom.theta_r_rad, geom.theta_f_rad);
  add_harmonic_roots(T(m.omega_y * radius_m), T(-m.forward_m_s), T(-m.vertical_m_s), &vt_roots);
  SectionSplits<T> vl_roots(geom.theta_r_rad, geom.theta_f_rad);
  add_harmonic_roots(m.lateral_m_s, T(m.omega_x * radius_m), T(m.omega_z * radius_m), &vl_roots);
  for (int i = 1; i + 1 < vt_roots.size(); ++i) out.add(vt_roots[i]);
  for (int i = 1; i + 1 < vl_roots.size(); ++i) out.add(vl_roots[i]);

  const Angle<T>& theta_f = geom.entry;
  const auto jt = [&](const T& th) { return tangential_displacement_times_spin(m, radius_m, make_angle(th), theta_f); };
  const auto djt = [&](const T& th) { return -shear_velocity(m, radius_m, make_angle(th)).tangential_m_s; };
  add_displacement_roots(vt_roots, jt, djt, &out);
  const auto jl = [&](const T& th) { return lateral_displacement_times_spin(m, radius_m, make_angle(th), theta_f); };
  const auto djl = [&](const T& th) { return -shear_velocity(m, radius_m, make_angle(th)).lateral_m_s; };
  add_displacement_roots(vl_roots, jl, djl, &out);
  return out;
}

}  // namespace wtim
