#include "soil_test_least_squares.h"

#include <cmath>

namespace wtim::lab {

const char* sigma_source_name(SigmaSource s) { return s == SigmaSource::kColumn ? "column" : "residuals"; }

namespace detail {

LeastSquaresSolution solve_block(ceres::Problem* problem, double* x, int n, int n_free, int readings, SigmaSource sigma,
                                 FitQuality* quality) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);

  quality->readings = readings;
  quality->dof = readings - n_free;
  quality->sigma = sigma;
  quality->converged = summary.termination_type == ceres::CONVERGENCE;
  quality->solver_message = summary.message;
  const double chi2 = 2.0 * summary.final_cost;  // Ceres' cost is half the sum of squares
  quality->chi2_per_dof = quality->dof > 0 ? chi2 / quality->dof : 0.0;

  LeastSquaresSolution s;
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
    // Without the readings' own sigma, the residual scatter is the noise.
    if (sigma == SigmaSource::kResiduals) s.covariance *= quality->chi2_per_dof;
    s.covariance_ok = s.covariance.allFinite();
  }
  if (sigma == SigmaSource::kResiduals) quality->chi2_per_dof = 1.0;
  return s;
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
