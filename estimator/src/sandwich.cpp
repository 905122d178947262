#include "wtim/estimator/sandwich.h"

#include <algorithm>
#include <cmath>

namespace wtim::estimator {

namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Andrews (1991), eq 6.4 for the Bartlett kernel: L = 1.1447 (alpha(1) n)^(1/3)
// with alpha(1) from an AR(1) fitted to each score component.  rho is held
// below 1 so that a near-unit-root score cannot ask for an infinite window.
constexpr double kMaxRho = 0.97;
// Samples of several wheels interleave in a window: a wheel's own slip error
// is correlated at lag = the number of wheels, not at lag 1.  The AR(1) is
// fitted at the first lag up to kMaxLag whose autocorrelation is significant
// (kSandwichZ / sqrt(n)), as rho = acf(l)^(1/l); at lag 1 when none is.
constexpr int kMaxLag = 8;

double autocorrelation(const Eigen::Map<const RowMajor>& s, Eigen::Index a, int lag) {
  double xy = 0.0, xx = 0.0;
  for (Eigen::Index t = lag; t < s.rows(); ++t) xy += s(t, a) * s(t - lag, a);
  for (Eigen::Index t = 0; t < s.rows(); ++t) xx += s(t, a) * s(t, a);
  return xx > 0.0 ? xy / xx : 0.0;
}

double ar1_coefficient(const Eigen::Map<const RowMajor>& s, Eigen::Index a) {
  const double significant = kSandwichZ / std::sqrt(static_cast<double>(s.rows()));
  for (int lag = 1; lag <= kMaxLag && lag < s.rows(); ++lag) {
    const double r = autocorrelation(s, a, lag);
    if (r > significant) return std::pow(r, 1.0 / lag);
  }
  return autocorrelation(s, a, 1);
}

int andrews_bandwidth(const Eigen::Map<const RowMajor>& s) {
  const Eigen::Index n = s.rows();
  double num = 0.0, den = 0.0;
  for (Eigen::Index a = 0; a < s.cols(); ++a) {
    double xx = 0.0;
    for (Eigen::Index t = 0; t < n; ++t) xx += s(t, a) * s(t, a);
    if (!(xx > 0.0)) continue;
    const double rho = std::clamp(ar1_coefficient(s, a), -kMaxRho, kMaxRho);
    double e2 = 0.0;
    for (Eigen::Index t = 1; t < n; ++t) e2 += std::pow(s(t, a) - rho * s(t - 1, a), 2);
    const double sigma4 = std::pow(e2 / static_cast<double>(n - 1), 2);
    num += 4.0 * rho * rho * sigma4 / (std::pow(1.0 - rho, 6) * std::pow(1.0 + rho, 2));
    den += sigma4 / std::pow(1.0 - rho, 4);
  }
  if (!(den > 0.0)) return 0;
  const double l = 1.1447 * std::cbrt(num / den * static_cast<double>(n));
  return static_cast<int>(std::min(std::floor(l), static_cast<double>(n / 2)));
}

}  // namespace

LongRunCovariance long_run_covariance(const double* scores, int n, int k) {
  LongRunCovariance out;
  const Eigen::Map<const RowMajor> s(scores, n, k);
  out.bandwidth = andrews_bandwidth(s);
  out.omega = s.transpose() * s;
  for (int l = 1; l <= out.bandwidth; ++l) {
    const double w = 1.0 - static_cast<double>(l) / (out.bandwidth + 1);
    const Eigen::MatrixXd gamma = s.bottomRows(n - l).transpose() * s.topRows(n - l);
    out.omega += w * (gamma + gamma.transpose());
    out.weight_sq_sum += 2.0 * w * w;
  }
  return out;
}

Sandwich sandwich_covariance(const Eigen::MatrixXd& covariance_si, const Prior& prior, const double* scores, int n,
                             int k, const Eigen::MatrixXd* reference) {
  const Eigen::MatrixXd& against = reference != nullptr ? *reference : covariance_si;
  Sandwich out;
  out.covariance_si = against;
  if (n < 2 * k || k == 0) return out;
  LongRunCovariance meat = long_run_covariance(scores, n, k);
  out.bandwidth = meat.bandwidth;
  meat.omega += prior_information(prior, k);
  out.covariance_si = covariance_si * meat.omega * covariance_si;
  out.covariance_si = 0.5 * (out.covariance_si + out.covariance_si.transpose());
  for (int i = 0; i < k; ++i) {
    out.largest_ratio = std::max(out.largest_ratio, out.covariance_si(i, i) / against(i, i));
  }
  // Var(Omega_hat) / Omega^2 = (2 / n) sum_l w_l^2 for Gaussian scores:
  // 2 / n at L = 0, about 4 L / (3 n) for large L (Andrews 1991).
  out.threshold = 1.0 + kSandwichZ * std::sqrt(2.0 * meat.weight_sq_sum / n);
  out.used = out.covariance_si.allFinite() && out.largest_ratio > out.threshold;
  if (!out.used) out.covariance_si = against;
  return out;
}

}  // namespace wtim::estimator
