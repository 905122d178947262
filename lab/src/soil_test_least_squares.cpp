#include "soil_test_least_squares.h"

#include <algorithm>
#include <cmath>

namespace wtim::lab {

const char* sigma_source_name(SigmaSource s) { return s == SigmaSource::kColumn ? "column" : "residuals"; }

namespace detail {

ceres::LossFunction* RobustReadings::add() {
  losses_.push_back(new ceres::LossFunctionWrapper(nullptr, ceres::TAKE_OWNERSHIP));
  return losses_.back();
}

void RobustReadings::use(Loss loss, double scale) {
  for (ceres::LossFunctionWrapper* wrapper : losses_) {
    ceres::LossFunction* f = nullptr;
    if (scale > 0.0) {
      f = loss == Loss::kHuber ? static_cast<ceres::LossFunction*>(new ceres::HuberLoss(scale))
                               : static_cast<ceres::LossFunction*>(new ceres::CauchyLoss(scale));
    }
    wrapper->Reset(f, ceres::TAKE_OWNERSHIP);
  }
}

void RobustReadings::drop(const std::vector<bool>& outlier) {
  for (std::size_t i = 0; i < losses_.size(); ++i) {
    losses_[i]->Reset(outlier[i] ? new ceres::ScaledLoss(nullptr, 0.0, ceres::TAKE_OWNERSHIP) : nullptr,
                      ceres::TAKE_OWNERSHIP);
  }
}

namespace {

ceres::Solver::Summary solve(ceres::Problem* problem) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  return summary;
}

/// Marks the outliers of the final fit and fills the counts and chi2 over the inliers.
std::vector<bool> mark_outliers(const std::vector<double>& r, int n_free, FitQuality* quality,
                                std::vector<int>* outliers) {
  const double scale = estimator::robust_sigma(r);
  std::vector<bool> outlier(r.size(), false);
  double chi2 = 0.0;
  int inliers = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    outlier[i] = scale > 0.0 && std::abs(r[i]) > kOutlierScales * scale;
    if (outlier[i]) {
      outliers->push_back(static_cast<int>(i));
    } else {
      chi2 += r[i] * r[i];
      ++inliers;
    }
  }
  quality->dof = inliers - n_free;
  quality->chi2_per_dof = quality->dof > 0 ? chi2 / quality->dof : 0.0;
  return outlier;
}

}  // namespace

LeastSquaresSolution solve_block(ceres::Problem* problem, double* x, int n, int n_free, RobustReadings* readings,
                                 SigmaSource sigma, FitQuality* quality) {
  ceres::Solver::Summary summary;
  for (int pass = 0; pass < kRobustPasses; ++pass) {
    const double scale = estimator::robust_sigma(readings->residuals());
    // Huber first, which is convex and finds the basin; then Cauchy, which
    // gives a gross outlier almost no weight.
    if (pass == 0) {
      readings->use(RobustReadings::Loss::kHuber, kHuberTuning * scale);
    } else {
      readings->use(RobustReadings::Loss::kCauchy, kCauchyTuning * scale);
    }
    summary = solve(problem);
    if (!summary.IsSolutionUsable()) break;
  }
  quality->readings = readings->size();
  quality->sigma = sigma;
  quality->converged = summary.termination_type == ceres::CONVERGENCE;
  quality->solver_message = summary.message;
  LeastSquaresSolution s;
  readings->drop(mark_outliers(readings->residuals(), n_free, quality, &s.outliers));

  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;  // detects a rank-deficient block instead of inverting it
  ceres::Covariance covariance(cov_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{x, x}};
  s.covariance = Eigen::MatrixXd::Zero(n, n);
  // Only at a finite, usable solution: Ceres' SVD of a Jacobian with
  // non-finite entries read out of bounds (SIGSEGV on a plate of 1e-200 m).
  bool finite = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  for (int i = 0; i < n; ++i) finite = finite && std::isfinite(x[i]);
  s.covariance_ok = finite && quality->dof > 0 && covariance.Compute(blocks, problem);
  if (s.covariance_ok) {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(n, n);
    covariance.GetCovarianceBlock(x, x, c.data());
    s.covariance = c;
    // Without the readings' own sigma, the inliers' scatter is the noise.
    if (sigma == SigmaSource::kResiduals) s.covariance *= quality->chi2_per_dof;
    s.covariance_ok = s.covariance.allFinite();
  }
  if (sigma == SigmaSource::kResiduals) quality->chi2_per_dof = 1.0;
  return s;
}

double inlier_rms(const std::vector<double>& residuals, const std::vector<int>& outliers) {
  double sq = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < residuals.size(); ++i) {
    if (std::find(outliers.begin(), outliers.end(), static_cast<int>(i)) != outliers.end()) continue;
    sq += residuals[i] * residuals[i];
    ++n;
  }
  return n > 0 ? std::sqrt(sq / n) : 0.0;
}

ParamEstimate estimate_of(Param id, double si_value, double si_std, bool covariance_ok) {
  const double to_config = 1.0 / param_info(id).config_to_si;
  ParamEstimate e;
  e.id = id;
  e.value = si_value * to_config;
  if (covariance_ok && std::isfinite(si_std)) {
    e.std = si_std * to_config;
    e.identifiable = true;
  } else {
    e.note = "the data do not determine it (singular information)";
  }
  return e;
}

}  // namespace detail
}  // namespace wtim::lab
