// Scalar helpers that work for double and for automatic-differentiation
// scalars (ceres::Jet) alike, without depending on Ceres.
//
// Every function here guards a singular point of the model explicitly, so that
// neither the value nor a derivative becomes NaN or Inf:
//   - acos at 1 (sinkage -> 0, eq 11, 29),
//   - sqrt at 0 (total shear displacement and shear-velocity norm, eq 21, 25),
//   - pow with a zero base and an exponent below one (eq 16, Table VI n = 0.5).
#pragma once

#include <cmath>
#include <type_traits>

#include "wtim/constants.h"

namespace wtim {


namespace detail {
template <typename T, typename = void>
struct HasScalarPart : std::false_type {};
template <typename T>
struct HasScalarPart<T, std::void_t<decltype(std::declval<const T&>().a)>> : std::true_type {};
}  // namespace detail

/// The plain value of a scalar: the double itself, or a Jet's scalar part
/// (recursively, for nested Jets).  Branches of the model decide on this value.
inline double value_of(double x) { return x; }
template <typename T, std::enable_if_t<detail::HasScalarPart<T>::value, int> = 0>
double value_of(const T& x) {
  return value_of(x.a);
}

template <typename T>
T square(const T& x) {
  return x * x;
}

template <typename T>
T clamp(const T& x, const T& lo, const T& hi) {
  if (x < lo) return lo;
  if (x > hi) return hi;
  return x;
}

/// Zero of x's scalar type, as 0 * x: a scalar whose derivative part is sized
/// at run time (a dynamically sized autodiff type) keeps x's dimension, which
/// a bare T(0) would not.
template <typename T>
T zero_like(const T& x) {
  return T(0) * x;
}

/// Sign with sgn(0) = 0, as a plain double (a sign carries no derivative).
template <typename T>
double sign_of(const T& x) {
  const double v = value_of(x);
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

/// acos(x) for x in [-1, 1].  At x >= 1 the true derivative is infinite
/// (theta_f ~ sqrt(2 h / r) as h -> 0); the guarded value is 0 with a zero
/// derivative, which is the limit of the integrated wrench (it vanishes there).
template <typename T>
T safe_acos(const T& x) {
  using std::acos;
  if (value_of(x) >= 1.0) return zero_like(x);  // derivative 0
  if (value_of(x) <= -1.0) return T(kPi) + zero_like(x);
  return acos(x);
}

/// sqrt(a^2 + b^2).  At exactly zero the norm has no derivative; |a| + |b| has
/// the same value (0) and a finite one-sided derivative.
template <typename T>
T safe_hypot(const T& a, const T& b) {
  using std::abs;
  using std::sqrt;
  const T n2 = a * a + b * b;
  if (!(value_of(n2) > 1e-300)) return abs(a) + abs(b);
  return sqrt(n2);
}

/// x^n for x >= 0 and n > 0.  A non-positive base gives exactly 0: the stress
/// law is zero outside the contact, and pow(0, n < 1) would have an infinite
/// derivative.  Inside the contact the Gauss nodes are interior points, so the
/// base there is strictly positive.
template <typename T, typename E>
T pow_nonneg(const T& x, const E& n) {
  using std::pow;
  if (!(value_of(x) > 0.0)) return zero_like(x);
  return pow(x, n);
}

/// The double path skips pow for the common n = 1 (pow(x, 1) is x exactly,
/// so the result is bit-identical); a Jet exponent keeps pow for d/dn.
inline double pow_nonneg(const double& x, const double& n) {
  if (!(x > 0.0)) return 0.0;
  if (n == 1.0) return x;
  return std::pow(x, n);
}

/// An angle with its cosine and sine, computed once and shared by every
/// term of the integrand at that angle.
template <typename T>
struct Angle {
  T rad, cos, sin;
};

template <typename T>
Angle<T> make_angle(const T& rad) {
  using std::cos;
  using std::sin;
  return Angle<T>{rad, cos(rad), sin(rad)};
}

}  // namespace wtim
