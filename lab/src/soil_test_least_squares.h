// The Ceres solve shared by the soil-test fits: one parameter block, its
// covariance by SVD of the Jacobian (a rank-deficient block is reported as
// such, not inverted), scaled by the residual variance when the readings
// carry no sigma of their own.
#pragma once

#include <string>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "wtim/lab/soil_test_estimate.h"

namespace wtim::lab::detail {

struct LeastSquaresSolution {
  bool covariance_ok = false;
  Eigen::MatrixXd covariance;  ///< of the block, in its own (scaled) units
};

/// Solves `problem` for the block x (size n, n_free of them not held) and fills `quality` (readings,
/// dof, chi2 per dof, convergence; the caller sets rms_Pa).
LeastSquaresSolution solve_block(ceres::Problem* problem, double* x, int n, int n_free, int readings, SigmaSource sigma,
                                 FitQuality* quality);

/// A parameter estimate in config units from its SI value and sigma.
ParamEstimate estimate_of(Param id, double si_value, double si_std, bool covariance_ok);

}  // namespace wtim::lab::detail
