// The joint fit over datasets that share parameters (issue 15, item 3): the
// paper's two wheels on one FJS-1 soil, a dataset split in two, datasets of
// two soils, own parameters per dataset, the agreement test's false-alarm
// rate over seeds, and bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator_cases.h"
#include "wtim/estimator/joint_fit.h"
#include "wtim/estimator/joint_fit_report.h"
#include "wtim/estimator/joint_theta_cost.h"

namespace wtim::estimator {
namespace {

using test::paper_config;

using test::dataset;
using test::spec;
using test::two_wheels;

const JointParam& entry(const JointFitResult& r, Param id, int dataset = -1) {
  for (const JointParam& p : r.params) {
    if (p.id == id && p.dataset == dataset) return p;
  }
  throw std::runtime_error(std::string("no entry ") + param_info(id).path);
}

double alone_std(const JointFitResult& r, std::size_t d, Param id) {
  const FitResult& a = r.datasets[d].alone;
  return a.posterior.std_si[a.free.index_of(id)];
}

constexpr std::array<std::pair<Param, double>, 3> kFjs1 = {
    {{Param::kCohesion, 800.0}, {Param::kFrictionAngle, 37.2 * kDegToRad}, {Param::kShearModulus, 0.020}}};

// The paper's wheels A (smooth, r 92 mm) and B (lugged, r 100 mm) on FJS-1:
// one soil explains both, inside 4 sigma, with a sigma no dataset reaches
// alone: the two informations add, so the joint sigma is about that of
// (C_A^-1 + C_B^-1)^-1.
TEST(JointFit, TwoWheelsOnOneSoilGiveTheSoilWithTheirInformationsAdded) {
  const JointFitResult r = fit_joint(two_wheels(1));
  ASSERT_FALSE(r.failed) << r.failure;
  EXPECT_EQ(r.params.size(), 3u);  // all shared
  for (const auto& [id, truth] : kFjs1) {
    const JointParam& p = entry(r, id);
    EXPECT_LT(std::abs(p.value_si - truth), 4.0 * p.std_si) << param_info(id).path;
    const double a = alone_std(r, 0, id), b = alone_std(r, 1, id);
    EXPECT_LT(p.std_si, std::min(a, b)) << param_info(id).path;
    // Information adds (diagonal of the combination; correlations make it
    // a bound, not an equality, so the tolerance is loose).
    constexpr double kCombinationTolerance = 0.35;
    const double combined = 1.0 / std::sqrt(1.0 / (a * a) + 1.0 / (b * b));
    EXPECT_NEAR(p.std_si / combined, 1.0, kCombinationTolerance) << param_info(id).path;
  }
  EXPECT_TRUE(r.agreement.tested);
  EXPECT_TRUE(r.agreement.agree()) << agreement_verdict(r.agreement);
  EXPECT_EQ(r.agreement.dof, 3);
  for (const JointDataset& d : r.datasets) EXPECT_EQ(d.samples_used, 48);
}

// A joint solve stopped at its start is failed, and gives no agreement
// verdict: "the datasets agree" from a failed fit would read as a result.
TEST(JointFit, AFailedJointFitGivesNoAgreementVerdict) {
  BatchFitSettings settings;
  settings.budget.max_iterations = 0;  // the solves stop at their start
  settings.robust_noise_passes = 0;
  settings.input_noise_passes = 0;
  settings.multi_start = false;  // its own solves would find the optimum
  const JointFitResult r = fit_joint(two_wheels(1), settings);
  for (const JointDataset& d : r.datasets) EXPECT_TRUE(d.alone.failed) << "stopped at its start";
  ASSERT_TRUE(r.failed) << "stopped at a start away from the optimum";
  EXPECT_FALSE(r.agreement.tested);
  EXPECT_NE(agreement_verdict(r.agreement).find("the joint fit failed"), std::string::npos)
      << agreement_verdict(r.agreement);
  const nlohmann::json report = joint_fit_report_json(r, std::vector<FitReportInputs>(r.datasets.size()));
  EXPECT_TRUE(report["failed"].get<bool>());
  EXPECT_FALSE(report["agreement"]["tested"].get<bool>());
  EXPECT_FALSE(report["agreement"].contains("agree"));
}

// One dataset split in two, both halves with the same model and every
// parameter shared: the joint fit is the fit of the whole, and its sigma too.
TEST(JointFit, ADatasetSplitInTwoGivesTheFitOfTheWhole) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const FitInput whole = dataset(truth, 7);
  JointFitInput split;
  split.datasets = {whole, whole};
  for (int half = 0; half < 2; ++half) {
    std::vector<FitSample>& s = split.datasets[static_cast<std::size_t>(half)].samples;
    std::vector<FitSample> kept;
    for (std::size_t i = static_cast<std::size_t>(half); i < whole.samples.size(); i += 2) kept.push_back(whole.samples[i]);
    s = kept;
  }
  split.shared = whole.free;
  // Both priors count once in the whole fit; the joint fit takes the shared
  // prior once too.  Compare like with like: no sandwich in either.
  BatchFitSettings settings;
  settings.sandwich = false;
  const FitResult single = fit_batch(whole, settings);
  const JointFitResult joint = fit_joint(split, settings);
  ASSERT_FALSE(single.failed) << single.failure;
  ASSERT_FALSE(joint.failed) << joint.failure;
  constexpr double kSameSigmas = 0.05;  // the solvers' tolerance, in posterior sigmas
  for (const auto& [id, truth_value] : kFjs1) {
    const int i = single.free.index_of(id);
    const JointParam& p = entry(joint, id);
    EXPECT_NEAR(p.value_si, single.params[id], kSameSigmas * single.posterior.std_si[i]) << param_info(id).path;
    EXPECT_NEAR(p.std_si / single.posterior.std_si[i], 1.0, 0.01) << param_info(id).path;
  }
  EXPECT_TRUE(joint.agreement.agree()) << agreement_verdict(joint.agreement);
}

// Wheel B's data from a soil 5 deg stronger: one soil cannot explain both.
TEST(JointFit, DatasetsOfDifferentSoilsDisagree) {
  JointFitInput in = two_wheels(2);
  ModelConfig stronger = paper_config("table4_fjs1_wheel_b.toml");
  stronger.params[Param::kFrictionAngle] += 5.0 * kDegToRad;
  in.datasets[1].samples = test::synthetic_run(stronger, spec(3)).samples;
  const JointFitResult r = fit_joint(in);
  ASSERT_FALSE(r.failed) << r.failure;
  ASSERT_TRUE(r.agreement.tested);
  EXPECT_FALSE(r.agreement.agree());
  EXPECT_LT(r.agreement.p_value, 1e-6);
  EXPECT_NE(agreement_verdict(r.agreement).find("disagree"), std::string::npos);
}

// c and phi shared, K each dataset's own (two preparations of the soil):
// each K is its dataset's, and the joint vector holds one per dataset.
TEST(JointFit, OwnParametersStayEachDatasets) {
  ModelConfig a = paper_config("table4_fjs1_wheel_a.toml");
  ModelConfig b = paper_config("table4_fjs1_wheel_b.toml");
  b.params[Param::kShearModulus] = 0.012;
  JointFitInput in;
  in.datasets.push_back(dataset(a, 4));
  in.datasets.push_back(dataset(b, 5));
  in.shared = select_free(in.datasets[0].free, "c,phi", "shared");
  const JointFitResult r = fit_joint(in);
  ASSERT_FALSE(r.failed) << r.failure;
  ASSERT_EQ(r.params.size(), 4u);  // c, phi, and a K per dataset
  const JointParam& k_a = entry(r, Param::kShearModulus, 0);
  const JointParam& k_b = entry(r, Param::kShearModulus, 1);
  EXPECT_LT(std::abs(k_a.value_si - 0.020), 4.0 * k_a.std_si);
  EXPECT_LT(std::abs(k_b.value_si - 0.012), 4.0 * k_b.std_si);
  EXPECT_NEAR(r.datasets[1].params[Param::kShearModulus], k_b.value_si, 1e-15);
  EXPECT_NEAR(r.datasets[0].params[Param::kCohesion], r.datasets[1].params[Param::kCohesion], 1e-12);
  EXPECT_TRUE(r.agreement.agree()) << agreement_verdict(r.agreement);
  EXPECT_EQ(r.agreement.dof, 2);
}

TEST(JointFit, BadInputNamesTheDatasetOrTheParameter) {
  JointFitInput one = two_wheels(1);
  one.datasets.pop_back();
  EXPECT_THROW(fit_joint(one), FitError);

  JointFitInput few = two_wheels(1);
  few.datasets[1].samples.resize(2);
  try {
    fit_joint(few);
    ADD_FAILURE() << "two samples for three parameters were fitted";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("dataset 2"), std::string::npos) << e.what();
  }

  JointFitInput other = two_wheels(1);
  other.datasets[1].free = FreeParameters::parse("c,phi");
  other.datasets[1].prior = weak_prior(other.datasets[1].free, other.datasets[1].model.params);
  EXPECT_THROW(fit_joint(other), FitError);

  EXPECT_THROW(select_free(FreeParameters::parse("c,phi,K"), "wheel.*", "--shared"), std::invalid_argument);
  try {
    select_free(FreeParameters::parse("c,phi,K"), "soil.*,wheel.radius", "--shared");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("wheel.radius"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--shared"), std::string::npos) << e.what();
  }
  EXPECT_EQ(select_free(FreeParameters::parse("c,phi,K,wheel.radius"), "soil.*", "--shared").size(), 3);
  EXPECT_EQ(select_free(FreeParameters::parse("c,phi,K"), "phi", "--shared").id(0), Param::kFrictionAngle);
}

/// y = (a x0 + b x1 + c x2, x0 x1 s): theta (x0, x1, x2) of two blocks, and s.
struct Product final : ceres::SizedCostFunction<2, 3, 1> {
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    const double* x = p[0];
    const double s = p[1][0];
    r[0] = 2 * x[0] + 3 * x[1] + 5 * x[2];
    r[1] = x[0] * x[1] * s;
    if (j != nullptr && j[0] != nullptr) {
      const double d[6] = {2, 3, 5, x[1] * s, x[0] * s, 0};
      std::copy(d, d + 6, j[0]);
    }
    if (j != nullptr && j[1] != nullptr) {
      j[1][0] = 0;
      j[1][1] = x[0] * x[1];
    }
    return true;
  }
};

// Theta's entries 0 and 2 shared (at shared 1 and 0), entry 1 own: the
// residuals are the wrapped cost's at the assembled theta, and each block's
// Jacobian holds theta's columns where they live.
TEST(JointThetaCost, AssemblesThetaAndSplitsItsJacobian) {
  const JointThetaCost cost(std::make_unique<Product>(), {{true, 1}, {false, 0}, {true, 0}}, 2, 1);
  const double shared[2] = {7.0, 11.0}, own[1] = {13.0}, s[1] = {0.5};
  const double* blocks[3] = {shared, own, s};
  double r[2], j_shared[4], j_own[2], j_s[2];
  double* jac[3] = {j_shared, j_own, j_s};
  ASSERT_TRUE(cost.Evaluate(blocks, r, jac));
  // theta = (11, 13, 7)
  EXPECT_DOUBLE_EQ(r[0], 2 * 11 + 3 * 13 + 5 * 7);
  EXPECT_DOUBLE_EQ(r[1], 11 * 13 * 0.5);
  EXPECT_DOUBLE_EQ(j_shared[0], 5);         // d r0 / d shared0 = theta2
  EXPECT_DOUBLE_EQ(j_shared[1], 2);         // d r0 / d shared1 = theta0
  EXPECT_DOUBLE_EQ(j_shared[3], 13 * 0.5);  // d r1 / d shared1
  EXPECT_DOUBLE_EQ(j_own[0], 3);
  EXPECT_DOUBLE_EQ(j_own[1], 11 * 0.5);
  EXPECT_DOUBLE_EQ(j_s[1], 11 * 13);
  EXPECT_EQ(cost.parameter_block_sizes(), (std::vector<int>{2, 1, 1}));
}

}  // namespace
}  // namespace wtim::estimator
