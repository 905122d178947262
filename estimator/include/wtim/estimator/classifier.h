// Terrain classification: each soil class is a Gaussian over the free
// parameters it gives (its values and spreads in data/soils.toml), scored
// against what the data say.  The estimate's own prior is taken out first
// (`fit_prior`), so that the class's spread takes its place: an estimate that
// is still its prior in some direction (clay's c from a sand's start) is not
// scored as a measurement there, and a class prior is not counted twice.
// Then d^2 = (x_data - mu)^T (Sigma_class + J^-1)^-1 (x_data - mu) on the
// directions the data informed (J: their information), and the confidence
// is the class's posterior probability among the classes (equal priors,
// Gaussian marginal likelihoods).  The answer is "unknown" when even the
// nearest class is farther than the chi-square gate (p-value below
// min_p_value, with as many dof as informed directions).
// Measured by bench_class_calibration (README).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "wtim/estimator/free_parameters.h"
#include "wtim/estimator/prior.h"
#include "wtim/estimator/soil_library.h"

namespace wtim::estimator {

inline constexpr const char* kUnknownSoil = "unknown";

struct ClassMatch {
  std::string id;
  double mahalanobis_sq = 0.0;
  int dims = 0;              ///< free parameters the class gives
  double p_value = 0.0;      ///< chi-square survival of mahalanobis_sq with informed_dims dof
  double probability = 0.0;  ///< among the classes
  int informed_dims = 0;     ///< of those, directions the data informed beyond the fit's prior
};

struct Classification {
  std::string id = kUnknownSoil;   ///< best class, or "unknown"
  double confidence = 0.0;         ///< probability of `id`; 0 when unknown
  std::vector<ClassMatch> ranked;  ///< most probable first
};

struct ClassifierSettings {
  double min_p_value = 0.01;  ///< gate: nearer than the 99 % chi-square quantile
  int min_dims = 2;           ///< a class must share this many free parameters
};

/// `covariance_si` is the estimate's (its top-left free x free block is
/// used); `fit_prior` the prior the estimate was fitted with, indexed like
/// `free` (nullptr: the estimate is the data's alone).  An estimate whose
/// covariance is not positive definite is "unknown".
Classification classify(const SoilLibrary& library, const FreeParameters& free, const Eigen::VectorXd& value_si,
                        const Eigen::MatrixXd& covariance_si, const Prior* fit_prior = nullptr,
                        const ClassifierSettings& settings = {});

/// P(chi2_dof > x): the regularised upper incomplete gamma Q(dof/2, x/2).
double chi2_survival(double x, int dof);

}  // namespace wtim::estimator
