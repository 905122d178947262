// analyse_posterior: sigmas only where the information says something above
// the eigensolver's rounding (the whole_fit fuzzer's find: NaN sigmas from an
// information matrix of eigenvalues 3.9e24 and -1.9e7, reported as success).
#include <gtest/gtest.h>

#include "wtim/estimator/posterior.h"
#include "wtim/estimator/prior.h"

namespace wtim::estimator {
namespace {

Prior unit_prior(int k) {
  Prior p;
  for (int i = 0; i < k; ++i) {
    p.mean_si[static_cast<std::size_t>(i)] = 0.0;
    p.std_si[static_cast<std::size_t>(i)] = 1.0;
  }
  return p;
}

TEST(Posterior, TheDataAddToThePriorAndTheSigmasFollow) {
  Eigen::Matrix2d info;
  info << 3.0, 0.0, 0.0, 99.0;
  const Posterior post = analyse_posterior(info, unit_prior(2));
  EXPECT_TRUE(post.well_posed);
  EXPECT_NEAR(post.std_si[0], 0.5, 1e-12);  // 1 / sqrt(1 + 3)
  EXPECT_NEAR(post.std_si[1], 0.1, 1e-12);  // 1 / sqrt(1 + 99)
  EXPECT_TRUE(analyse_posterior(Eigen::Matrix2d::Zero(), unit_prior(2)).well_posed) << "the prior alone";
}

TEST(Posterior, ADiagonalPriorAsAMatrixIsThePriorOfItsSigmas) {
  Eigen::Matrix3d info;
  info << 4.0, 1.0, 0.5, 1.0, 9.0, 2.0, 0.5, 2.0, 16.0;
  Prior diagonal = unit_prior(3);
  diagonal.std_si = {0.5, 2.0, 3.0};
  Prior matrix = diagonal;
  matrix.covariance_si = Eigen::Vector3d(0.25, 4.0, 9.0).asDiagonal();
  const Posterior a = analyse_posterior(info, diagonal), b = analyse_posterior(info, matrix);
  EXPECT_TRUE(a.covariance_si.isApprox(b.covariance_si, 1e-12)) << a.covariance_si << "\n" << b.covariance_si;
  EXPECT_TRUE(a.std_ratio.isApprox(b.std_ratio, 1e-12));
  EXPECT_TRUE(prior_information(matrix, 3).isApprox(prior_information(diagonal, 3), 1e-12));
}

TEST(Posterior, ACorrelatedPriorAloneIsItsOwnCovarianceAndDataShrinkIt) {
  // A reference fit's covariance as the prior (wtim diagnose --reference):
  // without data the posterior is that covariance, correlation included;
  // with data on the first parameter it is the Gaussian update,
  // (P0^-1 + I)^-1.
  Prior p = unit_prior(2);
  Eigen::Matrix2d c0;
  c0 << 4.0, 1.8, 1.8, 1.0;  // correlation 0.9
  p.covariance_si = c0;
  p.std_si = {2.0, 1.0};
  const Posterior alone = analyse_posterior(Eigen::Matrix2d::Zero(), p);
  EXPECT_TRUE(alone.well_posed);
  EXPECT_TRUE(alone.covariance_si.isApprox(c0, 1e-12)) << alone.covariance_si;
  EXPECT_NEAR(alone.correlation(0, 1), 0.9, 1e-12);
  Eigen::Matrix2d info = Eigen::Matrix2d::Zero();
  info(0, 0) = 25.0;
  const Posterior with_data = analyse_posterior(info, p);
  const Eigen::Matrix2d expected = (c0.inverse() + info).inverse();
  EXPECT_TRUE(with_data.covariance_si.isApprox(expected, 1e-12)) << with_data.covariance_si << "\n" << expected;
  EXPECT_LT(with_data.std_si[1], alone.std_si[1]) << "the data on the first inform the second through the prior's correlation";
}

TEST(Posterior, AnIndefiniteInformationIsNotWellPosed) {
  Eigen::Matrix2d info;
  info << 1.0, 0.0, 0.0, -5.0;  // no sum of J^T J: rounding, or a bug
  const Posterior post = analyse_posterior(info, unit_prior(2));
  EXPECT_FALSE(post.well_posed);
  EXPECT_FALSE(post.identifiable[0] || post.identifiable[1]);
}

TEST(Posterior, ADirectionLostInTheRoundingOfAnotherIsNotWellPosed) {
  // 4e24 in one direction: the other's eigenvalue (1 + 10) is below the
  // rounding of a double at that scale (~1e9) and cannot be known.
  Eigen::Matrix2d info;
  info << 4e24, 0.0, 0.0, 10.0;
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(0.3).toRotationMatrix();
  EXPECT_FALSE(analyse_posterior(r * info * r.transpose(), unit_prior(2)).well_posed);
  info(0, 0) = 4e6;  // well resolved
  EXPECT_TRUE(analyse_posterior(r * info * r.transpose(), unit_prior(2)).well_posed);
}

}  // namespace
}  // namespace wtim::estimator
