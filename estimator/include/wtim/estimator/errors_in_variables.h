// The exact errors-in-variables fit (issue 16, item 1): the reference for
// the effective-variance whitening of input_noise.h.
//
// Each sample gets its latent state z = (h, s, beta, W): the sinkage and the
// true inputs, with a prior residual of their own for each noisy input,
//
//   r_0   = (F_z(theta, h, s, beta) - W) / (equilibrium_rel_sigma * W_measured)
//   r_c   = huber((prediction_c(theta, h, s, beta) - measured_c) / sigma_c)
//   r_4+u = (z_u - measured_u) / sigma_u        (u = s, beta, W; 0 when exact)
//
// solved jointly with theta (the sinkage and the inputs are one block per
// sample, eliminated by the Schur complement; exact inputs are held by a
// SubsetManifold).  Its posterior marginalises the whole latent block.  It
// is not first order in sigma_u, and G is never held fixed: where the two
// agree, the whitening is good enough.  The memory per sample is about twice
// the standard fit's, so it is an option ([fit] input_noise), not the default.
#pragma once

#include <array>
#include <vector>

#include "wtim/estimator/fit_model.h"
#include "wtim/estimator/prior.h"
#include "wtim/estimator/window_solver.h"

namespace wtim::estimator {

/// A sample's latent block: sinkage [m], slip, slip angle [rad], load [N].
using LatentInputs = std::array<double, 4>;
constexpr int kEivResiduals = kSampleResiduals + kNumInputs;

/// The latent blocks at the measured inputs, with the given sinkages.
std::vector<LatentInputs> initial_latents(const FitSample* samples, int n, const double* sinkage_m);

/// Solves theta and every latent block in place (warm start on entry).
SolveOutcome solve_errors_in_variables(const FitModel& m, const Prior& prior, const SolverBudget& budget,
                                       const FitSample* samples, int n, double* theta, std::vector<LatentInputs>* z);

/// The data's information about theta with each latent block marginalised
/// (projection on the complement of its Jacobian's column space).
MarginalQuadratic eiv_marginal_quadratic(const FitModel& m, const FitSample* samples, int n, const double* theta,
                                         const std::vector<LatentInputs>& z);

/// chi2 of the solution: the channels' and the input priors' squared
/// normalised residuals.  Each noisy input adds a value and a latent
/// parameter, so the degrees of freedom are channel_values - free params.
struct EivChi2 {
  double chi2 = 0.0;
  int channel_values = 0;
  int failed = 0;
};
EivChi2 eiv_chi2(const FitModel& m, const FitSample* samples, int n, const double* theta,
                 const std::vector<LatentInputs>& z);

}  // namespace wtim::estimator
