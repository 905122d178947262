// How uncertain a fitted model's predictions are, per row: the delta method
// through the fit's covariance, sigma_c^2 = g_c^T Sigma g_c, with g_c the
// derivative of channel c's prediction (at the row's load equilibrium) in the
// free parameters.  g is a central difference over a tenth of each
// parameter's own sigma: small against the curvature the fit resolves, large
// against the equilibrium solve's tolerance.  For the report's bands
// (issue 15, item 9).
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "wtim/estimator/free_parameters.h"
#include "wtim/lab/residuals.h"

namespace wtim::lab {

/// Per row and channel, the prediction's sigma [channel unit]; -1 where it is
/// unknown (the row, or one of its perturbed solves, cannot be evaluated, or
/// the covariance is not usable).  `at` is evaluate_samples(model, samples),
/// which the caller has already.
std::vector<ChannelArray> prediction_sigma(const ModelConfig& model, const estimator::FreeParameters& free,
                                           const Eigen::MatrixXd& covariance_si,
                                           const std::vector<estimator::FitSample>& samples,
                                           const std::vector<SampleEvaluation>& at);

}  // namespace wtim::lab
