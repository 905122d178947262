// What every Ceres solve of the estimator shares (private to estimator/src):
// the solver options, the weak prior and physical bounds on theta, and the
// summary as a SolveOutcome.  window_solver.cpp (theta + sinkages) and
// errors_in_variables.cpp (theta + latent inputs) differ only in the
// per-sample blocks.
#pragma once

#include <ceres/ceres.h>

#include "wtim/estimator/fit_model.h"
#include "wtim/estimator/prior.h"
#include "wtim/estimator/window_solver.h"

namespace wtim::estimator::detail {

ceres::Solver::Options solver_options(const SolverBudget& budget);

/// Adds the weak prior on theta and sets theta's physical bounds (clamping
/// theta into them first).
void add_prior_and_bounds(const FitModel& m, const Prior& prior, ceres::Problem* problem, double* theta);

SolveOutcome outcome_of(const ceres::Solver::Summary& summary);

}  // namespace wtim::estimator::detail
