// Gauss-Legendre rules computed at compile time.  The nodes and weights are
// derived here (Newton's method on the Legendre polynomial), not copied from a
// table; tests check the defining property (exact for degree 2N-1).
#pragma once

#include <array>

#include "wtim/constants.h"

namespace wtim {

namespace detail {

// std::cos is not constexpr in C++17; a Taylor series on [-pi, pi] is exact to
// rounding for the initial guesses needed here.
constexpr double constexpr_cos(double x) {
  while (x > kPi) x -= 2 * kPi;
  while (x < -kPi) x += 2 * kPi;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 40; ++k) {
    term *= -x * x / ((2.0 * k - 1) * (2.0 * k));
    sum += term;
  }
  return sum;
}

constexpr double constexpr_abs(double x) { return x < 0 ? -x : x; }

/// P_n(x) and P_n'(x) by the three-term recurrence.
constexpr void legendre(int n, double x, double* p, double* dp) {
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= n; ++k) {
    const double pk = ((2.0 * k - 1) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = pk;
  }
  *p = n == 0 ? 1.0 : p1;
  *dp = n == 0 ? 0.0 : n * (x * p1 - p0) / (x * x - 1.0);
}
}  // namespace detail

template <int N>
struct GaussLegendreRule {
  std::array<double, N> nodes{};    ///< on [-1, 1], ascending
  std::array<double, N> weights{};  ///< sum to 2
};

template <int N>
constexpr GaussLegendreRule<N> make_gauss_legendre() {
  static_assert(N >= 1 && N <= 64, "Gauss-Legendre rule size out of range");
  GaussLegendreRule<N> rule{};
  for (int i = 0; i < N; ++i) {
    double x = -detail::constexpr_cos(kPi * (i + 0.75) / (N + 0.5));
    double p = 0, dp = 0;
    for (int it = 0; it < 100; ++it) {
      detail::legendre(N, x, &p, &dp);
      const double dx = p / dp;
      x -= dx;
      if (detail::constexpr_abs(dx) < 1e-17) break;
    }
    detail::legendre(N, x, &p, &dp);
    rule.nodes[i] = x;
    rule.weights[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  if (N % 2 == 1) rule.nodes[N / 2] = 0.0;  // exact centre node of odd rules
  return rule;
}

template <int N>
inline constexpr GaussLegendreRule<N> kGaussLegendre = make_gauss_legendre<N>();

}  // namespace wtim
