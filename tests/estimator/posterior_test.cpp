// analyse_posterior: sigmas only where the information says something above
// the eigensolver's rounding (the whole_fit fuzzer's find: NaN sigmas from an
// information matrix of eigenvalues 3.9e24 and -1.9e7, reported as success).
#include <gtest/gtest.h>

#include "wtim/estimator/posterior.h"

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
