// The sandwich (HAC) covariance (issue 16, item 2): when consecutive
// samples share errors (block means, an AR(1) slip error, a slowly drifting
// ground-speed error), the information matrix overstates what the data know.
// From each sample's score s_t = A_t^T r_t (its residual's gradient with the
// latent sinkage projected out), in sample order,
//
//   Omega = sum_l w_l sum_t s_t s_(t-l)^T,  w_l = 1 - |l| / (L + 1)   (Bartlett; Newey-West)
//   C_hac = C (Omega + P) C,               C = (H + P)^-1 the model-based covariance, P the prior's information
//
// with the bandwidth L from Andrews' (1991) AR(1) plug-in rule on the scores.
// The HAC estimate is noisier than C: its variance, relative, is
// (2 / n) sum_l w_l^2 for Gaussian scores (2 / n at L = 0, about 4 L / 3 n
// for large L; Andrews 1991).  It replaces C only when it exceeds C along
// some parameter by more than kSandwichZ of those sds: with white errors
// that happens in about 0.1 % of fits per parameter.
#pragma once

#include <Eigen/Core>

#include "wtim/estimator/prior.h"

namespace wtim::estimator {

/// One-sided 99.9 % normal quantile: the rate at which white errors switch
/// to the sandwich, per parameter.
constexpr double kSandwichZ = 3.09;

struct Sandwich {
  Eigen::MatrixXd covariance_si;
  int bandwidth = 0;          ///< L, in samples
  double largest_ratio = 1.0;  ///< max_i C_hac,ii / C_ii
  double threshold = 1.0;      ///< the ratio above which it is used
  bool used = false;           ///< largest_ratio > threshold: C_hac is the covariance to report
};

/// The scores' long-run covariance Omega (a sum over the n samples, not a
/// mean), its bandwidth L and sum_l w_l^2 over |l| <= L, from which its
/// relative variance is (2 / n) sum_l w_l^2.  The sandwich's meat and the
/// change detector's score test (change_detector.h) use the one estimate.
struct LongRunCovariance {
  Eigen::MatrixXd omega;
  int bandwidth = 0;
  double weight_sq_sum = 1.0;
};
LongRunCovariance long_run_covariance(const double* scores, int n, int k);

/// `scores` is n x k, row-major, in sample (time) order; `covariance_si` the
/// model-based C at the stated noise, the sandwich's bread.  `reference`, when
/// given, is the covariance it must exceed to be used, and what it falls back
/// to (a residual-scaled C); by default the bread.  Fewer than 2k samples:
/// not used.
Sandwich sandwich_covariance(const Eigen::MatrixXd& covariance_si, const Prior& prior, const double* scores, int n,
                             int k, const Eigen::MatrixXd* reference = nullptr);

}  // namespace wtim::estimator
