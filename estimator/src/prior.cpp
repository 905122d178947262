#include "wtim/estimator/prior.h"

#include <cmath>


namespace wtim::estimator {

double weak_prior_std(Param id, double value_si) { return param_info(id).prior.sigma_at(value_si); }

Eigen::MatrixXd prior_covariance(const Prior& prior, int k) {
  if (prior.covariance_si.rows() == k && prior.covariance_si.cols() == k) return prior.covariance_si;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(k, k);
  for (int i = 0; i < k; ++i) c(i, i) = prior.std_si[static_cast<std::size_t>(i)] * prior.std_si[static_cast<std::size_t>(i)];
  return c;
}

Eigen::MatrixXd prior_information(const Prior& prior, int k) {
  if (prior.covariance_si.rows() == k && prior.covariance_si.cols() == k) {
    return prior.covariance_si.ldlt().solve(Eigen::MatrixXd::Identity(k, k));
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(k, k);
  for (int i = 0; i < k; ++i) {
    const double sd = prior.std_si[static_cast<std::size_t>(i)];
    if (sd > 0.0 && std::isfinite(sd)) a(i, i) = 1.0 / (sd * sd);
  }
  return a;
}

Eigen::MatrixXd prior_sqrt_covariance(const Prior& prior, int k) {
  if (prior.covariance_si.rows() == k && prior.covariance_si.cols() == k) {
    return Eigen::LLT<Eigen::MatrixXd>(prior.covariance_si).matrixL();
  }
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(k, k);
  for (int i = 0; i < k; ++i) d(i, i) = prior.std_si[static_cast<std::size_t>(i)];
  return d;
}

Prior weak_prior(const FreeParameters& free, const Params<double>& params) {
  Prior prior;
  prior.source = "weak default";
  for (int i = 0; i < free.size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    prior.mean_si[k] = params[free.id(i)];
    prior.std_si[k] = weak_prior_std(free.id(i), params[free.id(i)]);
  }
  return prior;
}

}  // namespace wtim::estimator
