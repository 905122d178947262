// Gaussian priors on the free parameters, in SI units.  Weak by default: they
// make the information matrix invertible, so that a direction the data cannot
// see gets the prior's (wide) sigma instead of a pseudo-inverse's small one.
#pragma once

#include <array>
#include <string>

#include <Eigen/Dense>

#include "wtim/estimator/free_parameters.h"

namespace wtim::estimator {

struct Prior {
  std::array<double, kMaxFreeParams> mean_si{};
  std::array<double, kMaxFreeParams> std_si{};
  /// The full covariance when the parameters are correlated a priori (a
  /// reference fit's posterior, `wtim diagnose --reference`); empty: the
  /// prior is diag(std_si^2).  When set, std_si is its diagonal's root.
  Eigen::MatrixXd covariance_si;
  std::string source;  ///< "weak default", "config [priors]", "soils.toml class <id>", "reference fit <file>"
};

/// The prior's covariance of the first `k` parameters.
Eigen::MatrixXd prior_covariance(const Prior& prior, int k);
/// Its inverse, the information the prior adds; a parameter whose sigma is
/// not a positive finite number adds none (diagonal priors only).
Eigen::MatrixXd prior_information(const Prior& prior, int k);
/// L with L L^T = the prior's covariance (Cholesky, lower): the map from
/// prior-normalised coordinates, diag(std_si) for a diagonal prior.
Eigen::MatrixXd prior_sqrt_covariance(const Prior& prior, int k);

/// The weak default sigma of a parameter around `value_si`: the parameter
/// table's prior width (c 2 kPa or 100 %, phi 10 deg, K 1 cm or 100 %, others
/// 100 % or 1/1000 of the bounds).
double weak_prior_std(Param id, double value_si);

/// Weak priors centred on the start values of `params`.
Prior weak_prior(const FreeParameters& free, const Params<double>& params);

}  // namespace wtim::estimator
