// The lab's model-selection rules (model_selection.h): folds keep design
// points whole, the repeat scatter is the within-point standard deviation,
// the paired standard error behaves as a standard error, and implausible
// fits are named.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "paper_cases.h"
#include "wtim/lab/model_selection.h"

namespace wtim::lab {
namespace {

estimator::FitSample sample(double slip, double beta_deg, double load, double drawbar) {
  estimator::FitSample s;
  s.slip = slip;
  s.slip_angle_rad = beta_deg * kDegToRad;
  s.load_N = load;
  s.set(static_cast<int>(Channel::kDrawbar), drawbar);
  return s;
}

TEST(ModelSelection, RepeatsOfADesignPointAreOneGroupAndStayInOneFold) {
  std::vector<estimator::FitSample> s;
  for (int rep = 0; rep < 3; ++rep) {
    for (double slip : {0.1, 0.2, 0.3, 0.4, 0.5, 0.6}) {
      for (double beta : {0.0, 15.0}) s.push_back(sample(slip + 0.001 * rep, beta, 60.0 + rep, 1.0));  // load measured, not set
    }
  }
  const std::vector<int> groups = design_groups(s);
  EXPECT_EQ(std::set<int>(groups.begin(), groups.end()).size(), 12u);
  EXPECT_EQ(groups[0], groups[12]) << "a repeat is the same design point";
  const std::vector<int> fold = group_folds(groups, 5, 1);
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (groups[i] == groups[j]) {
        ASSERT_EQ(fold[i], fold[j]);
      }
    }
  }
  const std::vector<int> labels(s.size(), 7);
  const std::vector<int> one = design_groups(s, labels);
  EXPECT_EQ(std::set<int>(one.begin(), one.end()).size(), 1u) << "a group column overrides the design points";
}

TEST(ModelSelection, RepeatScatterIsTheWithinPointStandardDeviation) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.7);
  std::vector<estimator::FitSample> s;
  for (int point = 0; point < 60; ++point) {
    for (int rep = 0; rep < 3; ++rep) s.push_back(sample(0.01 * point, 0.0, 60.0, 10.0 * point + noise(rng)));
  }
  const RepeatScatter r = repeat_scatter(s, design_groups(s));
  const auto c = static_cast<std::size_t>(Channel::kDrawbar);
  EXPECT_EQ(r.dof[c], 120);
  EXPECT_NEAR(r.sigma[c], 0.7, 0.7 * 3.0 / std::sqrt(2.0 * 120.0));  // 3 standard errors of a sigma
  EXPECT_EQ(r.dof[static_cast<std::size_t>(Channel::kTorque)], 0) << "an unmeasured channel has no scatter";
}

HeldOut held_out(const std::vector<double>& per_group_sq, int per_group_n) {
  HeldOut h;
  h.resize(static_cast<int>(per_group_sq.size()));
  for (std::size_t g = 0; g < per_group_sq.size(); ++g) {
    h.sq_z[g] = per_group_sq[g];
    h.n[g] = per_group_n;
  }
  return h;
}

TEST(ModelSelection, ThePairedStandardErrorShrinksWithTheSquareRootOfTheGroups) {
  std::mt19937_64 rng(9);
  std::chi_squared_distribution<double> chi2(4.0);
  std::vector<double> a, b;
  for (int g = 0; g < 400; ++g) {
    const double common = chi2(rng);  // what both models miss alike cancels in the pairs
    a.push_back(common + chi2(rng) * 0.2);
    b.push_back(common + chi2(rng) * 0.2);
  }
  const double se_all = paired_score_se(held_out(a, 4), held_out(b, 4));
  const std::vector<double> a4(a.begin(), a.begin() + 100), b4(b.begin(), b.begin() + 100);
  const double se_quarter = paired_score_se(held_out(a4, 4), held_out(b4, 4));
  EXPECT_GT(se_all, 0.0);
  EXPECT_NEAR(se_quarter / se_all, 2.0, 0.5);  // sqrt(400 / 100), to sampling error
  EXPECT_EQ(paired_score_se(held_out(a, 4), held_out(a, 4)), 0.0) << "a model against itself";
  // The unpaired spread is much larger than the paired one: the pairing is what resolves a small difference.
  std::vector<double> shuffled = b;
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  EXPECT_GT(paired_score_se(held_out(a, 4), held_out(shuffled, 4)), 3.0 * se_all);
}

TEST(ModelSelection, AFitAtItsBoundOrOutsideEveryClassIsImplausible) {
  const ModelConfig wheel_a = test::paper_config("table4_fjs1_wheel_a.toml");
  const estimator::SoilLibrary lib =
      estimator::SoilLibrary::load(std::string(WTIM_SOURCE_DIR) + "/data/soils.toml");
  const std::vector<Param> free = {Param::kCohesion, Param::kFrictionAngle, Param::kShearModulus};
  EXPECT_TRUE(implausibilities(wheel_a, free, &lib, "").empty()) << "FJS-1 itself is a class";
  ModelConfig dry_sand_proxy = wheel_a;  // issue 15: c 9.6 kPa with phi 11.7 deg for dry sand
  dry_sand_proxy.params[Param::kCohesion] = 9600.0;
  dry_sand_proxy.params[Param::kFrictionAngle] = 11.7 * kDegToRad;
  const std::vector<Implausibility> proxy = implausibilities(dry_sand_proxy, free, &lib, "");
  ASSERT_EQ(proxy.size(), 1u);
  EXPECT_EQ(proxy[0].param, "soil") << "each value alone is plausible; together they are no class";
  ModelConfig at_bound = wheel_a;
  at_bound.params[Param::kFrictionAngle] = param_info(Param::kFrictionAngle).bounds.lower;
  const std::vector<Implausibility> bound = implausibilities(at_bound, free, nullptr, "");
  ASSERT_EQ(bound.size(), 1u);
  EXPECT_EQ(bound[0].param, "soil.friction_angle_deg");
  EXPECT_NE(bound[0].range.find("bound"), std::string::npos);
}

}  // namespace
}  // namespace wtim::lab
