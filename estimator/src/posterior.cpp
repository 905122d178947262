#include "wtim/estimator/posterior.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

namespace wtim::estimator {

const char* covariance_kind_name(CovarianceKind k) {
  switch (k) {
    case CovarianceKind::kStatedNoise:
      return "stated_noise";
    case CovarianceKind::kResidualScaled:
      return "residual_scaled";
    case CovarianceKind::kSandwich:
      return "sandwich";
  }
  return "stated_noise";
}

AccuracyTargets AccuracyTargets::from_parameter_table() {
  AccuracyTargets t;
  for (int i = 0; i < kNumParams; ++i) t.two_sigma[static_cast<std::size_t>(i)] = param_info(static_cast<Param>(i)).accuracy;
  return t;
}

bool identifiable(const AccuracyTargets& targets, Param id, double value_si, double std_si, double std_ratio) {
  const AccuracyTarget& t = targets.two_sigma[static_cast<std::size_t>(id)];
  if (!t.stated()) return std_ratio <= targets.prior_ratio;
  return 2.0 * std_si <= t.two_sigma_at(value_si);
}

bool Posterior::all_identifiable() const {
  for (bool b : identifiable) {
    if (!b) return false;
  }
  return !identifiable.empty();
}

Posterior analyse_posterior(const Eigen::MatrixXd& data_information, const Prior& prior, double identifiable_ratio) {
  const auto k = data_information.rows();
  Eigen::VectorXd prior_std(k);
  for (Eigen::Index i = 0; i < k; ++i) prior_std[i] = prior.std_si[static_cast<std::size_t>(i)];
  return analyse_posterior(data_information, prior_sqrt_covariance(prior, static_cast<int>(k)), prior_std,
                           identifiable_ratio);
}

Posterior analyse_posterior(const Eigen::MatrixXd& data_information, const Eigen::MatrixXd& l,
                            const Eigen::VectorXd& prior_std_si, double identifiable_ratio) {
  const auto k = data_information.rows();
  // Prior-normalised coordinates: theta = L u with L L^T the prior's
  // covariance (diag of its sigmas when it is diagonal), where the prior is
  // the identity and Hn = L^T I L + 1.
  const Eigen::MatrixXd hn = l.transpose() * data_information * l + Eigen::MatrixXd::Identity(k, k);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (hn + hn.transpose()));
  Posterior post;
  post.eigenvalues = eig.eigenvalues();
  post.eigenvectors = eig.eigenvectors();
  // The prior alone gives eigenvalues of exactly 1, and data only add to
  // them; and the smallest must stand clear of the eigensolver's rounding,
  // about eps * the largest, or its sigma is noise.  A fuzzed fit of 8 rows
  // had eigenvalues 3.9e24 and -1.9e7: -1.9e7 is rounding at that scale.
  constexpr double kPriorFloorTolerance = 1e-6;
  constexpr double kEigenRounding = 64.0;       ///< rounding of an eigenvalue, in eps * the largest
  constexpr double kResolvedFraction = 0.01;    ///< ... at most this part of the smallest
  const double lambda_min = post.eigenvalues.minCoeff(), lambda_max = post.eigenvalues.maxCoeff();
  post.well_posed = eig.info() == Eigen::Success && post.eigenvalues.allFinite() &&
                    lambda_min >= 1.0 - kPriorFloorTolerance &&
                    kEigenRounding * std::numeric_limits<double>::epsilon() * lambda_max <=
                        kResolvedFraction * lambda_min;
  // Hn^-1 = V diag(1/lambda) V^T; every lambda >= 1 because of the prior.
  const Eigen::MatrixXd cov_n =
      post.eigenvectors * post.eigenvalues.cwiseInverse().asDiagonal() * post.eigenvectors.transpose();
  post.covariance_si = l * cov_n * l.transpose();
  post.std_si = post.covariance_si.diagonal().cwiseSqrt();
  post.std_ratio.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) post.std_ratio[i] = post.std_si[i] / prior_std_si[i];
  post.correlation = post.covariance_si;
  for (Eigen::Index i = 0; i < k; ++i) {
    for (Eigen::Index j = 0; j < k; ++j) post.correlation(i, j) /= post.std_si[i] * post.std_si[j];
  }
  post.well_posed = post.well_posed && post.std_si.allFinite();
  for (Eigen::Index i = 0; i < k; ++i) {
    post.identifiable.push_back(post.well_posed && post.std_ratio[i] <= identifiable_ratio);
  }
  return post;
}

namespace {
/// Each free parameter's verdict from the posterior's sigmas.
void judge_identifiable(const FreeParameters& free, const double* theta, const AccuracyTargets& targets,
                        Posterior* post) {
  for (int i = 0; i < free.size(); ++i) {
    post->identifiable[static_cast<std::size_t>(i)] =
        post->well_posed && identifiable(targets, free.id(i), theta[i], post->std_si[i], post->std_ratio[i]);
  }
}
}  // namespace

Posterior analyse_posterior(const Eigen::MatrixXd& data_information, const Prior& prior, const FreeParameters& free,
                            const double* theta, const AccuracyTargets& targets) {
  Posterior post = analyse_posterior(data_information, prior, targets.prior_ratio);
  judge_identifiable(free, theta, targets, &post);
  return post;
}

Posterior with_covariance(Posterior post, const Eigen::MatrixXd& covariance_si, const Prior& prior,
                          const FreeParameters& free, const double* theta, const AccuracyTargets& targets) {
  const auto k = covariance_si.rows();
  post.covariance_si = covariance_si;
  post.std_si = covariance_si.diagonal().cwiseSqrt();
  for (Eigen::Index i = 0; i < k; ++i) {
    post.std_ratio[i] = post.std_si[i] / prior.std_si[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < k; ++j) post.correlation(i, j) = covariance_si(i, j) / (post.std_si[i] * post.std_si[j]);
  }
  post.well_posed = post.well_posed && post.std_si.allFinite();
  judge_identifiable(free, theta, targets, &post);
  return post;
}

GaussNewtonStep gauss_newton_step(const Eigen::VectorXd& data_gradient, const Posterior& post, const Prior& prior,
                                  const double* theta) {
  const auto k = data_gradient.size();
  Eigen::VectorXd offset(k);
  for (Eigen::Index i = 0; i < k; ++i) offset[i] = theta[i] - prior.mean_si[static_cast<std::size_t>(i)];
  return gauss_newton_step(data_gradient, post, prior_information(prior, static_cast<int>(k)), offset);
}

GaussNewtonStep gauss_newton_step(const Eigen::VectorXd& data_gradient, const Posterior& post,
                                  const Eigen::MatrixXd& prior_information, const Eigen::VectorXd& prior_offset_si) {
  const auto k = data_gradient.size();
  const Eigen::VectorXd g = data_gradient + prior_information * prior_offset_si;
  GaussNewtonStep step;
  step.delta_si = -post.covariance_si * g;
  step.cost_decrease = -0.5 * g.dot(step.delta_si);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double sigmas = std::abs(step.delta_si[i]) / post.std_si[i];
    if (sigmas > step.largest_sigmas || step.largest < 0) {
      step.largest_sigmas = sigmas;
      step.largest = static_cast<int>(i);
    }
  }
  return step;
}

}  // namespace wtim::estimator
