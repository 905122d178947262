#include "wtim/estimator/slip_correlation.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace wtim::estimator {

Eigen::MatrixXd correlated_slip_meat(const FitSample* samples, int n, const double* slip_scores, int k,
                                     double correlation_time_s) {
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(k, k);
  if (!(correlation_time_s > 0.0) || n < 2) return meat;
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> b(slip_scores, n, k);
  // By wheel, then time: each wheel's samples in a run, so that the pairs
  // within the horizon are neighbours.
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [samples](int a, int c) {
    return samples[a].wheel != samples[c].wheel ? samples[a].wheel < samples[c].wheel
                                                : samples[a].time_s < samples[c].time_s;
  });
  const double horizon_s = kSlipCorrelationHorizon * correlation_time_s;
  // Over ordered pairs x < y: sum rho b_x b_y^T, then M = that + its
  // transpose.  The outer product goes straight into the sum (no temporary
  // per pair: the online update has about 10^4 pairs in a window).
  Eigen::MatrixXd half = Eigen::MatrixXd::Zero(k, k);
  for (std::size_t x = 0; x < order.size(); ++x) {
    const FitSample& si = samples[order[x]];
    for (std::size_t y = x + 1; y < order.size(); ++y) {
      const FitSample& sj = samples[order[y]];
      const double dt = sj.time_s - si.time_s;
      if (sj.wheel != si.wheel || dt > horizon_s) break;
      half.noalias() += std::exp(-dt / correlation_time_s) * b.row(order[x]).transpose() * b.row(order[y]);
    }
  }
  meat = half + half.transpose();
  return meat;
}

Eigen::MatrixXd with_correlated_slip(const Eigen::MatrixXd& covariance_si, const Eigen::MatrixXd& meat, double scale) {
  Eigen::MatrixXd c = covariance_si + covariance_si * meat * covariance_si / scale;
  return 0.5 * (c + c.transpose());
}

}  // namespace wtim::estimator
