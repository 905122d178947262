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
/// The noise's split is measured only when the window's samples differ in
/// their output fraction by at least this standard deviation: otherwise the
/// two factors are one (kappa = lambda), which M already holds.
constexpr double kMinOutputFractionSpread = 0.1;
/// Neither factor below this fraction of the mean one: W must stay positive
/// definite where a noisy regression puts one part at zero.
constexpr double kMinFactorFraction = 0.05;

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
/// in-sample scores sum to the prior's gradient, not to zero.  `index` gets
/// each kept row's sample.
int centred_rows(const double* scores, int n, int k, std::vector<double>* rows, std::vector<int>* index) {
  rows->clear();
  index->clear();
  std::vector<double> mean(static_cast<std::size_t>(k), 0.0);
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const double* row = scores + static_cast<std::ptrdiff_t>(i) * k;
    if (std::all_of(row, row + k, [](double v) { return v == 0.0; })) continue;
    rows->insert(rows->end(), row, row + k);
    index->push_back(i);
    for (int j = 0; j < k; ++j) mean[static_cast<std::size_t>(j)] += row[j];
    ++kept;
  }
  for (int i = 0; i < kept; ++i)
    for (int j = 0; j < k; ++j) (*rows)[static_cast<std::size_t>(i * k + j)] -= mean[static_cast<std::size_t>(j)] / kept;
  return kept;
}

struct NoiseFactors {
  double output = 1.0, input = 1.0;
};

/// W = kappa H_out + lambda H_in, from the total H and its output part.
Small noise_information(double kappa, double lambda, const Small& total, const Small& output) {
  return kappa * output + lambda * (total - output);
}

/// kappa and lambda from E |g_t|^2 = kappa tr H_out,t + lambda tr H_in,t
/// (scaled units): the least-squares line of r_t = |g_t|^2 / tr H_t against
/// the output fraction f_t = tr H_out,t / tr H_t, r = lambda + (kappa -
/// lambda) f, each factor bounded below (kMinFactorFraction).  `leverage`
/// undoes the in-sample shrinkage, as for Omega.
NoiseFactors measure_noise_factors(const ScoreWindow& w, const std::vector<double>& rows, const std::vector<int>& index,
                                   const SmallVector& scale, double leverage) {
  NoiseFactors out;
  const int k = w.free_count;
  if (w.output_information == nullptr || w.information_diagonals == nullptr || w.output_diagonals == nullptr) return out;
  std::vector<double> r, f;
  r.reserve(index.size());
  f.reserve(index.size());
  for (std::size_t i = 0; i < index.size(); ++i) {
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(index[i]) * k;
    double y = 0.0, total = 0.0, output = 0.0;
    for (int j = 0; j < k; ++j) {
      const double s2 = scale(j) * scale(j);
      y += s2 * rows[i * static_cast<std::size_t>(k) + static_cast<std::size_t>(j)] *
           rows[i * static_cast<std::size_t>(k) + static_cast<std::size_t>(j)];
      total += s2 * w.information_diagonals[at + j];
      output += s2 * w.output_diagonals[at + j];
    }
    if (!(total > 0.0) || !std::isfinite(y)) continue;
    r.push_back(leverage * y / total);
    f.push_back(std::clamp(output / total, 0.0, 1.0));
  }
  const double n = static_cast<double>(r.size());
  if (n < 2.0) return out;
  const auto mean = [n](const std::vector<double>& v) {
    double a = 0.0;
    for (double x : v) a += x;
    return a / n;
  };
  const double r_mean = mean(r), f_mean = mean(f);
  double sff = 0.0, sfr = 0.0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    sff += (f[i] - f_mean) * (f[i] - f_mean);
    sfr += (f[i] - f_mean) * (r[i] - r_mean);
  }
  if (!(r_mean > 0.0) || !(sff / n >= kMinOutputFractionSpread * kMinOutputFractionSpread)) return out;
  const double slope = sfr / sff;
  double input = r_mean - slope * f_mean, output = input + slope;
  const double floor = kMinFactorFraction * r_mean;
  // One factor at its floor: the other is the least-squares fit of the rest.
  const auto refit = [&](bool output_fixed, double fixed) {
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const double x = output_fixed ? 1.0 - f[i] : f[i];
      num += x * (r[i] - fixed * (output_fixed ? f[i] : 1.0 - f[i]));
      den += x * x;
    }
    return den > 0.0 ? std::max(floor, num / den) : floor;
  };
  if (input < floor) {
    input = floor;
    output = refit(false, input);
  } else if (output < floor) {
    output = floor;
    input = refit(true, output);
  }
  out.output = output;
  out.input = input;
  return out;
}

}  // namespace

ScoreReference measure_score_reference(const ScoreWindow& w, const ScoreHistory& history, double alpha) {
  ScoreReference out;
  const int k = w.free_count;
  if (k <= 0 || k > kMaxFreeParams || w.scores == nullptr || !(alpha > 0.0 && alpha < 1.0)) return out;
  std::vector<double> rows;
  std::vector<int> index;
  const int n = centred_rows(w.scores, w.n, k, &rows, &index);
  if (n < 2 * k + 2) return out;
  const Eigen::Map<const Eigen::MatrixXd> h(w.information, k, k), c(w.covariance, k, k);
  const SmallVector scale = c.diagonal().cwiseSqrt();
  if (!scale.allFinite() || !(scale.minCoeff() > 0.0)) return out;
  const auto to_scaled = [&scale](const Small& a) -> Small { return scale.asDiagonal() * a * scale.asDiagonal(); };

  const LongRunCovariance lr = long_run_covariance(rows.data(), n, k);
  // In-sample scores are short of a new sample's by the fit's leverage.
  const double leverage = static_cast<double>(n) / (n - k);
  const Small omega = to_scaled(lr.omega) * leverage;
  const NoiseFactors factors = measure_noise_factors(w, rows, index, scale, leverage);
  // W = kappa H_out + lambda H_in; H itself where the split is not measured.
  const auto weighted = [&factors](const Small& total, const Small& output) {
    return noise_information(factors.output, factors.input, total, output);
  };
  const Small information = to_scaled(h);
  const Small noise = w.output_information != nullptr
                          ? weighted(information, to_scaled(Eigen::Map<const Eigen::MatrixXd>(w.output_information, k, k)))
                          : information;
  if (!(information.trace() > 0.0) || !(noise.trace() > 0.0)) return out;
  Small m = relative_long_run(omega, noise);
  double dof = n / lr.weight_sq_sum;
  if (history.n >= 2 * k + 2 && history.scores != nullptr) {
    const LongRunCovariance old = long_run_covariance(history.scores, history.n, k);
    const Small old_noise = weighted(to_scaled(history.information_sum.topLeftCorner(k, k)),
                                     to_scaled(history.output_information_sum.topLeftCorner(k, k)));
    if (old_noise.trace() > 0.0) {
      m += positive_part(relative_long_run(to_scaled(old.omega), old_noise) - m);
      dof = std::min(dof, history.n / old.weight_sq_sum);
    }
  }
  if (!(dof > kMinDof) || !m.allFinite()) return out;
  const Small c_scaled = scale.cwiseInverse().asDiagonal() * c * scale.cwiseInverse().asDiagonal();
  // The estimate's error through the same long-run covariance: with the
  // older innovations' M, Omega = H^(1/2) M H^(1/2) is larger than the
  // window's own, and the estimate shares the slow errors the fit absorbed.
  const Small root = psd_power(noise, 0.5);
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
  out.output_factor = factors.output;
  out.input_factor = factors.input;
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

ScoreStatistic score_statistic(const ScoreReference& r, const ScoreVector& score_sum, const ScoreMatrix& information_sum,
                               const ScoreMatrix& output_information_sum) {
  ScoreStatistic out;
  if (!r.ready) return out;
  const int k = r.free_count;
  const SmallVector scale = r.scale.head(k);
  const SmallVector g = scale.asDiagonal() * score_sum.head(k);
  const Small h = scale.asDiagonal() * information_sum.topLeftCorner(k, k) * scale.asDiagonal();
  const Small h_out = scale.asDiagonal() * output_information_sum.topLeftCorner(k, k) * scale.asDiagonal();
  const Small root = psd_power(noise_information(r.output_factor, r.input_factor, h, h_out), 0.5);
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
