// What every Ceres solve of the estimator shares (private to estimator/src):
// the solver options, the weak prior and physical bounds on theta, and the
// summary as a SolveOutcome.  window_solver.cpp (theta + sinkages) and
// errors_in_variables.cpp (theta + latent inputs) differ only in the
// per-sample blocks.
#pragma once

#include <functional>
#include <memory>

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

/// The rows of `samples` as RowGroupCost blocks (row_group_cost.h), each
/// group's sinkages bounded to [kMinSinkageFraction, kMaxLatentSinkageFraction]
/// of the radius (clamped there first) and put in the ordering's group 0,
/// eliminated first.  `add` puts one group's cost into `problem` with the
/// theta blocks it needs (solve_window: theta; the joint fit: its shared and
/// own blocks) and `sinkages` last.
using AddRowGroup = std::function<void(std::unique_ptr<ceres::CostFunction> cost, double* sinkages)>;
void add_row_groups(const FitModel& m, const FitSample* samples, int n, double* sinkage_m, JacobianMemo* const* memo,
                    const ResidualWhitening* whitening, const AddRowGroup& add, ceres::Problem* problem,
                    ceres::ParameterBlockOrdering* ordering);

/// An IterationObserver as a Ceres callback, on `options` when it is set;
/// the returned object must outlive the solve.
std::unique_ptr<ceres::IterationCallback> report_iterations(const IterationObserver* on_iteration,
                                                            ceres::Solver::Options* options);

}  // namespace wtim::estimator::detail
