// The Ceres solve shared by the soil-test fits: one parameter block, its
// covariance by SVD of the Jacobian (a rank-deficient block is reported as
// such, not inverted), scaled by the residual variance when the readings
// carry no sigma of their own.
//
// The solve is robust: one plate reading of 1e6 Pa among 20 good ones gave
// k_phi = -1.0e12 with n at its bound, "converged" (issue 14, item 6).  Each
// reading's residual goes through a Huber loss, then a Cauchy loss, whose
// scale is the robust (MAD) scale of the residuals (estimator::robust_sigma),
// re-estimated over a few solves; a reading
// beyond kOutlierScales robust scales is an outlier, named in the report and
// left out of the covariance and chi2.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "wtim/estimator/noise_model.h"  // robust_sigma: the MAD scale
#include "wtim/lab/soil_test_estimate.h"

namespace wtim::lab::detail {

struct LeastSquaresSolution {
  bool covariance_ok = false;
  Eigen::MatrixXd covariance;  ///< of the block, in its own (scaled) units
  std::vector<int> outliers;   ///< indices of the readings set aside
};

/// Huber's and Cauchy's tuning constants, in robust scales: each 95 %
/// efficient on Gaussian readings (Holland and Welsch, 1977), so that clean
/// data fit as by least squares.  Huber's loss is convex and takes the first
/// solve from the start; Cauchy's then sets gross outliers almost aside.
inline constexpr double kHuberTuning = 1.345;
inline constexpr double kCauchyTuning = 2.385;
/// Beyond this many robust scales a reading is an outlier: a Gaussian reading
/// lands there with probability 6e-7, once in a million tests of 20 readings.
inline constexpr double kOutlierScales = 5.0;
/// Solves with the loss scale re-estimated between them: from the start, from
/// the first robust fit, and once more to settle.
inline constexpr int kRobustPasses = 3;

/// One loss per reading, so that the solve can be robust and the covariance
/// can leave the outliers out.  The problem owns the losses.
class RobustReadings {
 public:
  /// `residuals` gives every reading's residual (over its sigma) at the
  /// block's current value, in the order the readings were added.
  explicit RobustReadings(std::function<std::vector<double>()> residuals) : residuals_(std::move(residuals)) {}
  /// The loss to pass to AddResidualBlock for the next reading.
  ceres::LossFunction* add();

  std::vector<double> residuals() const { return residuals_(); }
  enum class Loss { kHuber, kCauchy };
  /// Every reading's loss: Huber or Cauchy at `scale`, or plain (scale 0: exact data).
  void use(Loss loss, double scale);
  /// Plain least squares for the inliers, zero weight for the outliers.
  void drop(const std::vector<bool>& outlier);
  int size() const { return static_cast<int>(losses_.size()); }

 private:
  std::function<std::vector<double>()> residuals_;
  std::vector<ceres::LossFunctionWrapper*> losses_;
};


/// Solves `problem` for the block x (size n, n_free of them not held),
/// robustly over `readings`, and fills `quality` (readings, outliers, dof,
/// chi2 per dof, convergence; the caller sets rms_Pa).
LeastSquaresSolution solve_block(ceres::Problem* problem, double* x, int n, int n_free, RobustReadings* readings,
                                 SigmaSource sigma, FitQuality* quality);

/// RMS of `residuals` [Pa] without the `outliers` (indices).
double inlier_rms(const std::vector<double>& residuals, const std::vector<int>& outliers);

/// A parameter estimate in config units from its SI value and sigma.
ParamEstimate estimate_of(Param id, double si_value, double si_std, bool covariance_ok);

}  // namespace wtim::lab::detail
