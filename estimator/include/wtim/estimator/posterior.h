// Covariance and identifiability from the information matrix with the weak
// priors added.  The analysis is done on the prior-normalised information
// Hn = D (H_data + P^-1) D, D = diag(prior std): an eigenvalue of 1 means the
// data add nothing to the prior along that direction.  Because the priors
// make Hn invertible, a direction the data cannot see gets the prior's wide
// sigma; a pseudo-inverse would have reported it small.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "wtim/estimator/free_parameters.h"
#include "wtim/estimator/prior.h"
#include "wtim/params.h"

namespace wtim::estimator {

/// A parameter without an accuracy target is identifiable when the data
/// shrink its sigma to at most this fraction of the prior's, i.e. they carry
/// >= 15x the prior's information.
constexpr double kIdentifiableStdRatio = 0.25;

/// The 2-sigma accuracy each parameter must reach to be called identifiable
/// (issue 16, item 5), by Param: the parameter table's (params.h: phi
/// 1.5 deg, K 15 %, c the larger of 0.3 kPa and 30 %) unless [accuracy]
/// says otherwise.  What a controller needs, not how wide the prior was: a
/// class prior cannot make a parameter identifiable, nor a weak one hide it.
struct AccuracyTargets {
  std::array<AccuracyTarget, kNumParams> two_sigma{};
  double prior_ratio = kIdentifiableStdRatio;  ///< for parameters without a target
  static AccuracyTargets from_parameter_table();
};

/// Whether free parameter i, at value_si with posterior sigma std_si and
/// prior-normalised sigma std_ratio, is identifiable under `targets`.
bool identifiable(const AccuracyTargets& targets, Param id, double value_si, double std_si, double std_ratio);

/// What a covariance rests on (issue 16, item 2), the same words in the JSON
/// and the LCM message (soil_estimate_t::COVARIANCE_*, the same order: a
/// test checks it).
enum class CovarianceKind {
  kStatedNoise,     ///< the stated sigmas, and the residuals agree with them
  kResidualScaled,  ///< a sigma estimated from the residuals, or inflated by chi2/dof
  kSandwich,        ///< a sandwich (HAC) estimate from per-sample scores
};
const char* covariance_kind_name(CovarianceKind k);  ///< "stated_noise", "residual_scaled", "sandwich"

struct Posterior {
  Eigen::MatrixXd covariance_si;
  Eigen::VectorXd std_si;
  Eigen::MatrixXd correlation;
  Eigen::VectorXd eigenvalues;   ///< of Hn, ascending; 1 = prior only
  Eigen::MatrixXd eigenvectors;  ///< columns, in prior-normalised coordinates
  Eigen::VectorXd std_ratio;     ///< posterior std / prior std
  std::vector<bool> identifiable;
  bool all_identifiable() const;
  /// Every eigenvalue of Hn finite and >= 1 (the prior's floor), and the
  /// smallest resolved above the eigensolver's rounding, so every sigma is a
  /// number that means something.  False: no sigma can be trusted, a batch
  /// fit with such a posterior is failed, and an online estimate is not
  /// called converged.
  bool well_posed = true;
};

/// The analysis for any number of parameters, from L with L L^T = the
/// prior's covariance and the prior's sigmas: a joint fit's vector
/// (joint_fit.h) can hold more than kMaxFreeParams.  Identifiable by the
/// prior rule only.
Posterior analyse_posterior(const Eigen::MatrixXd& data_information, const Eigen::MatrixXd& prior_sqrt_covariance,
                            const Eigen::VectorXd& prior_std_si, double identifiable_ratio);
/// With the prior rule only (no accuracy targets): for tests and analyses
/// that do not name their parameters.
Posterior analyse_posterior(const Eigen::MatrixXd& data_information, const Prior& prior,
                            double identifiable_ratio = kIdentifiableStdRatio);
/// With the accuracy targets of the free parameters at theta.
Posterior analyse_posterior(const Eigen::MatrixXd& data_information, const Prior& prior, const FreeParameters& free,
                            const double* theta, const AccuracyTargets& targets);

/// A solve ended at its optimum when one more Gauss-Newton step would move
/// no parameter by more than this many posterior sigmas ...
constexpr double kConvergedStepSigmas = 0.5;
/// ... or lower the cost (1/2 chi^2) by at most this much: a step of d sigma
/// lowers it by d^2 / 2, so 0.1 is within about half a sigma.
constexpr double kConvergedCostChange = 0.1;

/// `post` with another covariance (e.g. the sandwich): std, std_ratio,
/// correlation and identifiable follow it; the eigen-analysis stays.
Posterior with_covariance(Posterior post, const Eigen::MatrixXd& covariance_si, const Prior& prior,
                          const FreeParameters& free, const double* theta, const AccuracyTargets& targets);

/// One more Gauss-Newton step from theta: delta = -(H + P^-1)^-1 (g + P^-1
/// (theta - mu)), from the data gradient g = J^T r and the posterior.
struct GaussNewtonStep {
  Eigen::VectorXd delta_si;
  double cost_decrease = 0.0;  ///< predicted, of 1/2 chi^2
  double largest_sigmas = 0.0;  ///< max_i |delta_i| / posterior sigma_i
  int largest = -1;             ///< its parameter index
  bool near_optimum(double step_sigmas = kConvergedStepSigmas, double cost_change = kConvergedCostChange) const {
    return largest_sigmas <= step_sigmas || cost_decrease <= cost_change;
  }
};
GaussNewtonStep gauss_newton_step(const Eigen::VectorXd& data_gradient, const Posterior& post, const Prior& prior,
                                  const double* theta);
/// The same from the prior's information and theta - prior mean, of any size.
GaussNewtonStep gauss_newton_step(const Eigen::VectorXd& data_gradient, const Posterior& post,
                                  const Eigen::MatrixXd& prior_information, const Eigen::VectorXd& prior_offset_si);

}  // namespace wtim::estimator
