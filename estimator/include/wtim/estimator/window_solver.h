// One nonlinear least-squares solve over a set of samples: free parameters
// theta plus one latent sinkage per sample, Ceres Levenberg-Marquardt with
// the sinkages eliminated by the Schur complement (DENSE_SCHUR), physical
// bounds and weak priors.  Shared by the batch fit and the online estimator.
#pragma once

#include <functional>

#include <string>

#include <Eigen/Core>

#include "wtim/estimator/fit_model.h"
#include "wtim/estimator/jacobian_memo.h"
#include "wtim/estimator/prior.h"

namespace wtim::estimator {

struct SolveOutcome {
  int iterations = 0;
  int successful_steps = 0;  ///< iterations whose step was accepted (the start point not counted)
  bool converged = false;    ///< Ceres reported CONVERGENCE
  bool usable = false;       ///< a usable solution (converged, or budget hit after progress)
  std::string termination;   ///< Ceres' termination type, e.g. "CONVERGENCE"
  std::string message;       ///< Ceres' message
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double solver_time_s = 0.0;
  int jacobian_evaluations = 0;  ///< passes of Jets over every sample
  int residual_evaluations = 0;
};

/// Lower and upper bound of a latent sinkage, as fractions of the radius.
constexpr double kMinSinkageFraction = 1e-6;
constexpr double kMaxLatentSinkageFraction = 0.95;

/// Sets every sinkage_m[i] <= 0 to the equilibrium sinkage at theta (warm
/// start for new samples); leaves the others.  Returns how many failed (their
/// sinkage is then a guess of 0.2 r).
int initialise_sinkages(const FitModel& m, const double* theta, const FitSample* samples, int n, double* sinkage_m);

/// Solves in place: theta (free.size()) and sinkage_m (n) are the warm start
/// on entry and the solution on exit.  Samples must have resolved sigmas.
/// With `memo` (n pointers, see jacobian_memo.h), each sample's last
/// Jacobian is reused where the point is unchanged and remembered for the next.
/// `on_iteration`, when given and set, is called after each iteration with
/// its number and cost (the batch fit's progress; the online update passes none).
/// `whitening` (n entries, or null for none) whitens the residuals of the
/// samples with input noise (input_noise.h); the same goes for the
/// functions below.
using IterationObserver = std::function<void(int iteration, double cost)>;
SolveOutcome solve_window(const FitModel& m, const Prior& prior, const SolverBudget& budget, const FitSample* samples,
                          int n, double* theta, double* sinkage_m, JacobianMemo* const* memo = nullptr,
                          const IterationObserver* on_iteration = nullptr,
                          const ResidualWhitening* whitening = nullptr);

/// The Gauss-Newton model of the data cost in theta at a point, the sinkages
/// marginalised: information J^T J and gradient J^T r, both Schur
/// complements of each sample's 1-D sinkage block (SI units).
struct MarginalQuadratic {
  Eigen::MatrixXd information;
  Eigen::VectorXd gradient;
  int failed = 0;  ///< samples whose model evaluation failed (left out)
  /// With `with_scores`: n x k, row-major, each sample's own A^T r (0 for a
  /// failed one), in sample order, for the sandwich covariance (sandwich.h).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> scores;
  /// With `with_slip_scores` and whitening: n x k, each sample's A^T
  /// (0, slip_response), the score's response to a one-sigma slip error of
  /// its own (0 without active whitening), for slip_correlation.h.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> slip_scores;
  /// With `with_scores`, the split of the score covariance into the part of
  /// the output noise and the rest (the inputs', input_noise.h), for the
  /// change detector's score test (score_test.h): the sum of A^T Q A, with
  /// Q = L^-1 diag(sigma_c^2) L^-T the whitened output covariance (I without
  /// input noise), and each sample's diagonal of A^T A and of A^T Q A.
  Eigen::MatrixXd output_information;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> information_diagonals;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> output_diagonals;
};
MarginalQuadratic marginal_quadratic(const FitModel& m, const FitSample* samples, int n, const double* theta,
                                     const double* sinkage_m, JacobianMemo* const* memo = nullptr,
                                     const ResidualWhitening* whitening = nullptr, bool with_scores = false,
                                     bool with_slip_scores = false);

/// A new sample's score A^T r (k) and information A^T A (k x k,
/// column-major) at theta: its latent sinkage at the equilibrium of its
/// measured load, then eliminated as in marginal_quadratic, so that it is
/// the same kind of score as a window's own (the change detector's score
/// test, score_test.h).  `initial_sinkage_m` warm-starts the equilibrium
/// (0: none).  `output_information` (k x k, may be null) gets the output
/// noise's part of the information (MarginalQuadratic).  False when the
/// model cannot be evaluated there.
bool sample_score(const FitModel& m, const FitSample& sample, const double* theta, const ResidualWhitening* whitening,
                  double initial_sinkage_m, double* score, double* information, double* output_information = nullptr);

/// The data's information about theta with the sinkages marginalised
/// (Schur complement of each sample's 1-D sinkage block), J^T J in SI units.
/// Samples whose model evaluation fails are skipped and counted.  With
/// `memo`, the solve's last Jacobians are used where they are at this point.
Eigen::MatrixXd marginal_information(const FitModel& m, const FitSample* samples, int n, const double* theta,
                                     const double* sinkage_m, int* failed, JacobianMemo* const* memo = nullptr,
                                     const ResidualWhitening* whitening = nullptr);

/// Refreshes whitening[i] of every sample with input noise at (theta,
/// sinkage_m[i]); a sample whose G cannot be evaluated keeps inactive
/// whitening (its input noise is then left out).  Returns how many are active.
int whiten_window(const FitModel& m, const double* theta, const FitSample* samples, int n, const double* sinkage_m,
                  ResidualWhitening* whitening);

}  // namespace wtim::estimator
