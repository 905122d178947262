// An FJS-1 estimate (wheel A, c, phi and K near the paper's soil, with a
// correlated covariance) for the feed-forward's tests and benchmark.
#pragma once

#include <array>

#include <Eigen/Core>

#include "paper_cases.h"
#include "wtim/estimator/feed_forward.h"

namespace wtim::test {

/// Holds the model and values its view points to: keep it alive, and do not copy it.
struct Fjs1Estimate {
  estimator::FitModel model;
  std::array<double, estimator::kMaxFreeParams> theta{};
  estimator::EstimateView view;

  Fjs1Estimate() {
    const ModelConfig c = paper_config("table4_fjs1_wheel_a.toml");
    model = estimator::FitModel{c.params, c.options, estimator::FreeParameters::parse("c,phi,K"), {}};
    theta = {800.0, 37.2 * kDegToRad, 0.020};
    const Eigen::Vector3d sd(100.0, 0.8 * kDegToRad, 0.002);
    const Eigen::Matrix3d corr = (Eigen::Matrix3d() << 1.0, -0.6, 0.1, -0.6, 1.0, 0.5, 0.1, 0.5, 1.0).finished();
    view.model = &model;
    view.theta_si = theta.data();
    view.covariance_si = sd.asDiagonal() * corr * sd.asDiagonal();
    view.range = estimator::DataRange{0.05, 0.8, 50.0, 80.0};
  }
  Fjs1Estimate(const Fjs1Estimate&) = delete;
  Fjs1Estimate& operator=(const Fjs1Estimate&) = delete;
};

}  // namespace wtim::test
