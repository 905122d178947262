// What a fit holds fixed: the model (fixed parameters and options), which
// parameters are free and how residuals are formed.
#pragma once

#include "wtim/estimator/free_parameters.h"
#include "wtim/estimator/sample_cost.h"
#include "wtim/params.h"

namespace wtim::estimator {

struct FitModel {
  Params<double> params;  ///< fixed values; the free ones are overwritten by theta
  ModelOptions options;
  FreeParameters free;
  ResidualSettings residual;

  /// `params` with the free entries set to theta.
  Params<double> with(const double* theta) const {
    Params<double> p = params;
    for (int i = 0; i < free.size(); ++i) p[free.id(i)] = theta[i];
    return p;
  }
};

/// How long one solve may run.  Tests bound iterations; the robot bounds time.
struct SolverBudget {
  int max_iterations = 100;
  double max_solver_time_s = 1e6;
  /// Stop when the cost changes by less than this fraction.  Online, a warm
  /// start moves little per update, so a looser tolerance saves iterations.
  double function_tolerance = 1e-10;
  /// Levenberg-Marquardt's first trust region (Ceres' default 1e4).  Its
  /// damping is scaled by the diagonal of J^T J, which the stiff F_z = W
  /// residuals dominate even along the directions their sinkages cancel:
  /// from a warm start the default damps a step to a tenth of the Gauss-
  /// Newton step (measured: one iteration closed 10 % of a 0.5 sigma gap).
  /// Near the optimum a large radius takes the Gauss-Newton step at once.
  double initial_trust_region_radius = 1e4;
};

}  // namespace wtim::estimator
