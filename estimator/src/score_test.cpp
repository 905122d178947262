#include "wtim/estimator/score_test.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <boost/math/distributions/fisher_f.hpp>

#include "wtim/estimator/sandwich.h"

namespace wtim::estimator {

namespace {

/// Eigenvalues below this fraction of the largest are no direction: a
/// parameter the samples do not inform (c from ten samples of sand) must not
/// be divided by a rounding error.
constexpr double kRankTolerance = 1e-9;
/// Fewer effective degrees of freedom than this in Omega's estimate: the F
/// quantile at alpha ~ 1e-7 would be astronomical, the test is off.
constexpr double kMinDof = 4.0;

/// At most k x k, never on the heap: update() runs per sample.
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxFreeParams, kMaxFreeParams>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxFreeParams, 1>;

/// a^power of a symmetric positive semi-definite matrix, directions under
/// kRankTolerance left out (a pseudo-power for negative powers).
Small psd_power(const Small& a, double power) {
  const Eigen::SelfAdjointEigenSolver<Small> es(0.5 * (a + a.transpose()));
  const SmallVector& l = es.eigenvalues();
  const double top = l.size() > 0 ? l.maxCoeff() : 0.0;
  SmallVector f(l.size());
  for (Eigen::Index i = 0; i < l.size(); ++i) f(i) = top > 0.0 && l(i) > kRankTolerance * top ? std::pow(l(i), power) : 0.0;
  return es.eigenvectors() * f.asDiagonal() * es.eigenvectors().transpose();
}

Small positive_part(const Small& a) {
  const Eigen::SelfAdjointEigenSolver<Small> es(0.5 * (a + a.transpose()));
  const SmallVector l = es.eigenvalues().cwiseMax(0.0);
  return es.eigenvectors() * l.asDiagonal() * es.eigenvectors().transpose();
}

/// M = H^(-1/2) Omega H^(-1/2).
Small relative_long_run(const Small& omega, const Small& information) {
  const Small r = psd_power(information, -0.5);
  return r * omega * r;
}

/// The rows of `scores` that are not all zero (a failed sample's), centred:
/// in-sample scores sum to the prior's gradient, not to zero.
int centred_rows(const double* scores, int n, int k, std::vector<double>* rows) {
  rows->clear();
  std::vector<double> mean(static_cast<std::size_t>(k), 0.0);
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const double* row = scores + static_cast<std::ptrdiff_t>(i) * k;
    if (std::all_of(row, row + k, [](double v) { return v == 0.0; })) continue;
    rows->insert(rows->end(), row, row + k);
    for (int j = 0; j < k; ++j) mean[static_cast<std::size_t>(j)] += row[j];
    ++kept;
  }
  for (int i = 0; i < kept; ++i)
    for (int j = 0; j < k; ++j) (*rows)[static_cast<std::size_t>(i * k + j)] -= mean[static_cast<std::size_t>(j)] / kept;
  return kept;
}

}  // namespace

ScoreReference measure_score_reference(const ScoreWindow& w, const ScoreHistory& history, double alpha) {
  ScoreReference out;
  const int k = w.free_count;
  if (k <= 0 || k > kMaxFreeParams || w.scores == nullptr || !(alpha > 0.0 && alpha < 1.0)) return out;
  std::vector<double> rows;
  const int n = centred_rows(w.scores, w.n, k, &rows);
  if (n < 2 * k + 2) return out;
  const Eigen::Map<const Eigen::MatrixXd> h(w.information, k, k), c(w.covariance, k, k);
  const SmallVector scale = c.diagonal().cwiseSqrt();
  if (!scale.allFinite() || !(scale.minCoeff() > 0.0)) return out;
  const auto to_scaled = [&scale](const Small& a) -> Small { return scale.asDiagonal() * a * scale.asDiagonal(); };

  const LongRunCovariance lr = long_run_covariance(rows.data(), n, k);
  // In-sample scores are short of a new sample's by the fit's leverage.
  const Small omega = to_scaled(lr.omega) * (static_cast<double>(n) / (n - k));
  const Small information = to_scaled(h);
  if (!(information.trace() > 0.0)) return out;
  Small m = relative_long_run(omega, information);
  double dof = n / lr.weight_sq_sum;
  if (history.n >= 2 * k + 2 && history.scores != nullptr) {
    const LongRunCovariance old = long_run_covariance(history.scores, history.n, k);
    const Small old_information = to_scaled(history.information_sum.topLeftCorner(k, k));
    if (old_information.trace() > 0.0) {
      m += positive_part(relative_long_run(to_scaled(old.omega), old_information) - m);
      dof = std::min(dof, history.n / old.weight_sq_sum);
    }
  }
  if (!(dof > kMinDof) || !m.allFinite()) return out;
  const Small c_scaled = scale.cwiseInverse().asDiagonal() * c * scale.cwiseInverse().asDiagonal();
  // The estimate's error through the same long-run covariance: with the
  // older innovations' M, Omega = H^(1/2) M H^(1/2) is larger than the
  // window's own, and the estimate shares the slow errors the fit absorbed.
  const Small root = psd_power(information, 0.5);
  Small error = c_scaled * (root * m * root) * c_scaled;
  const auto scaled_back = [&](const double* a) -> Small {
    const Eigen::Map<const Eigen::MatrixXd> m_si(a, k, k);
    return scale.cwiseInverse().asDiagonal() * m_si * scale.cwiseInverse().asDiagonal();
  };
  if (w.added_covariance != nullptr) {
    const Small added = scaled_back(w.added_covariance);
    if (added.allFinite()) error += positive_part(added);
  }
  if (w.reported_covariance != nullptr) {
    const Small reported = scaled_back(w.reported_covariance);
    if (reported.allFinite()) error += positive_part(reported - error);
  }
  out.estimate_covariance.topLeftCorner(k, k) = error;
  out.long_run.topLeftCorner(k, k) = m;
  out.scale.head(k) = scale;
  out.free_count = k;
  out.dof = dof;
  std::copy(w.theta, w.theta + k, out.theta.begin());
  for (int p = 1; p <= k; ++p) {
    const boost::math::fisher_f_distribution<double> f(p, dof);
    out.threshold[static_cast<std::size_t>(p)] = p * boost::math::quantile(boost::math::complement(f, alpha));
  }
  out.ready = true;
  return out;
}

ScoreStatistic score_statistic(const ScoreReference& r, const ScoreVector& score_sum, const ScoreMatrix& information_sum) {
  ScoreStatistic out;
  if (!r.ready) return out;
  const int k = r.free_count;
  const SmallVector scale = r.scale.head(k);
  const SmallVector g = scale.asDiagonal() * score_sum.head(k);
  const Small h = scale.asDiagonal() * information_sum.topLeftCorner(k, k) * scale.asDiagonal();
  const Small root = psd_power(h, 0.5);
  const Small v =
      root * r.long_run.topLeftCorner(k, k) * root + h * r.estimate_covariance.topLeftCorner(k, k) * h;
  const Eigen::SelfAdjointEigenSolver<Small> es(0.5 * (v + v.transpose()));
  const SmallVector& l = es.eigenvalues();
  const double top = l.size() > 0 ? l.maxCoeff() : 0.0;
  if (!(top > 0.0) || !std::isfinite(top)) return out;
  const SmallVector u = es.eigenvectors().transpose() * g;
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    if (!(l(i) > kRankTolerance * top)) continue;
    out.t += u(i) * u(i) / l(i);
    ++out.rank;
  }
  if (out.rank == 0 || !std::isfinite(out.t)) return ScoreStatistic{};
  out.ratio = out.t / r.threshold[static_cast<std::size_t>(out.rank)];
  return out;
}

}  // namespace wtim::estimator
