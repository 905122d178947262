// A slip error shared by consecutive samples of one wheel, as a slowly
// drifting ground-speed error makes it (issue 16: "AR(1) correlated slip
// error"), stated as a correlation time tau: the slip errors of two samples
// of one wheel correlate as rho_ij = exp(-|t_i - t_j| / tau).
//
// The fit keeps the weights of independent samples (the effective-variance
// whitening of input_noise.h, which already holds each sample's own slip
// variance); what the shared error changes is the covariance of its
// estimate.  The sandwich with the stated correlation gives it:
//
//   C = S + S M S,   M = sum over pairs i != j of one wheel of rho_ij b_i b_j^T
//
// with S the covariance at independent samples and b_i the marginal score's
// response to a one-sigma slip error in sample i (MarginalQuadratic::
// slip_scores).  It is model-based, from the stated tau: the HAC estimate
// (sandwich.h) cannot see a correlation that lasts ten samples in a window
// of fifty, and under-covered by half there (README, "sigma calibration").
#pragma once

#include <Eigen/Core>

#include "wtim/estimator/fit_sample.h"

namespace wtim::estimator {

/// Pairs further apart than this many correlation times are left out
/// (rho < 1e-6).
constexpr double kSlipCorrelationHorizon = 13.8;

/// M of the header, k x k, from n samples (any order, any wheels) and their
/// slip_scores (n x k, row-major); zero for tau <= 0.
Eigen::MatrixXd correlated_slip_meat(const FitSample* samples, int n, const double* slip_scores, int k,
                                     double correlation_time_s);

/// S + S M S / scale: `scale` is the covariance's residual scale (chi2/dof
/// when the stated noise was inflated, else 1), which S already carries.
Eigen::MatrixXd with_correlated_slip(const Eigen::MatrixXd& covariance_si, const Eigen::MatrixXd& meat, double scale);

}  // namespace wtim::estimator
