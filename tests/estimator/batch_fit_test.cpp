// The batch fit: recovery from a perturbed start, honest sigma when the data
// cannot separate the parameters, noise-source reporting, bad input and
// determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "synthetic_data.h"
#include "wtim/estimator/batch_fit.h"

namespace wtim::estimator {
namespace {

using test::paper_config;

/// A start far from FJS-1 (c 800 Pa, phi 37.2 deg, K 2 cm).
ModelConfig perturbed_fjs1() {
  ModelConfig c = paper_config("table4_fjs1_wheel_a.toml");
  c.params[Param::kCohesion] = 1500.0;
  c.params[Param::kFrictionAngle] = 30.0 * kDegToRad;
  c.params[Param::kShearModulus] = 0.01;
  return c;
}

FitInput input_for(const ModelConfig& start, std::vector<FitSample> samples, const std::string& free = "c,phi,K") {
  FitInput in;
  in.model = start;
  in.free = FreeParameters::parse(free);
  in.prior = weak_prior(in.free, start.params);
  in.samples = std::move(samples);
  return in;
}

test::SyntheticSpec fjs1_spec() {
  test::SyntheticSpec s;
  s.loads_N = {50.0, 65.0, 80.0};
  s.slips = test::slip_range(0.05, 0.8, 0.05);
  return s;
}

double value(const FitResult& r, Param p) { return r.params[p]; }
double std_of(const FitResult& r, Param p) { return r.posterior.std_si[r.free.index_of(p)]; }

TEST(BatchFit, RecoversFjs1WithinTheIssueBoundsFromAPerturbedStart) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const FitResult r = fit_batch(input_for(perturbed_fjs1(), test::synthetic_run(truth, fjs1_spec()).samples));
  EXPECT_TRUE(r.solve.converged) << r.solve.message;
  // Identifiable means 2 sigma within the accuracy target (issue 16): c and
  // K are; phi's sigma from 48 rows is 1.0 deg, 2 sigma above its 1.5 deg.
  const AccuracyTargets targets = AccuracyTargets::from_parameter_table();
  for (int i = 0; i < r.free.size(); ++i) {
    const Param id = r.free.id(i);
    const double two_sigma = targets.two_sigma[static_cast<std::size_t>(id)].two_sigma_at(r.params[id]);
    EXPECT_EQ(r.posterior.identifiable[static_cast<std::size_t>(i)], 2.0 * std_of(r, id) <= two_sigma) << r.free.path(i);
  }
  EXPECT_TRUE(r.posterior.identifiable[static_cast<std::size_t>(r.free.index_of(Param::kCohesion))]);
  EXPECT_TRUE(r.posterior.identifiable[static_cast<std::size_t>(r.free.index_of(Param::kShearModulus))]);
  EXPECT_NEAR(value(r, Param::kFrictionAngle) / kDegToRad, 37.2, test::kPhiBound_deg);
  EXPECT_NEAR(value(r, Param::kShearModulus), 0.020, test::kShearModulusBoundRel * 0.020);
  EXPECT_TRUE(test::cohesion_within(value(r, Param::kCohesion), 800.0)) << value(r, Param::kCohesion);
  // The truth is inside 4 sigma of the reported uncertainty.
  EXPECT_LT(std::abs(value(r, Param::kFrictionAngle) - 37.2 * kDegToRad), 4 * std_of(r, Param::kFrictionAngle));
  EXPECT_LT(std::abs(value(r, Param::kShearModulus) - 0.020), 4 * std_of(r, Param::kShearModulus));
  // Equilibrium holds at the solution far below the noise.
  EXPECT_LT(r.max_equilibrium_error_N, 1e-2);
  EXPECT_TRUE(r.channels[static_cast<std::size_t>(Channel::kDrawbar)].source == NoiseSource::kPerSample);
}

TEST(BatchFit, OneSlipOneLoadIsNotIdentifiableAndGetsWideSigma) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  test::SyntheticSpec spec = fjs1_spec();
  spec.loads_N = {65.0};
  spec.slips = std::vector<double>(20, 0.3);  // twenty repeats of one operating point
  const FitInput in = input_for(perturbed_fjs1(), test::synthetic_run(truth, spec).samples);
  const FitResult r = fit_batch(in);
  EXPECT_FALSE(r.posterior.all_identifiable());
  // Two channels at one point cannot fix three parameters: the weakest
  // direction keeps (nearly) the prior's information only.
  EXPECT_LT(r.posterior.eigenvalues[0], 2.0);
  int wide = 0;
  for (int i = 0; i < r.free.size(); ++i) {
    if (!r.posterior.identifiable[static_cast<std::size_t>(i)]) {
      EXPECT_GT(r.posterior.std_si[i], 0.25 * in.prior.std_si[static_cast<std::size_t>(i)]) << r.free.path(i);
      ++wide;
    }
  }
  EXPECT_GE(wide, 1);
}

TEST(BatchFit, ReportsWhereTheNoiseSigmaCameFrom) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  test::SyntheticSpec spec = fjs1_spec();
  spec.state_sigma = false;
  const test::SyntheticRun run = test::synthetic_run(truth, spec);
  FitInput in = input_for(perturbed_fjs1(), run.samples);
  in.noise.std[static_cast<std::size_t>(Channel::kTorque)] = run.torque_sigma_Nm;  // [noise] torque only
  const FitResult r = fit_batch(in);
  EXPECT_EQ(r.channels[static_cast<std::size_t>(Channel::kTorque)].source, NoiseSource::kConfig);
  EXPECT_EQ(r.channels[static_cast<std::size_t>(Channel::kDrawbar)].source, NoiseSource::kRobustEstimate);
  EXPECT_EQ(r.channels[static_cast<std::size_t>(Channel::kLateral)].source, NoiseSource::kAbsent);
  // The robust estimate lands near the true drawbar sigma (48 residuals).
  EXPECT_NEAR(r.channels[static_cast<std::size_t>(Channel::kDrawbar)].sigma, run.drawbar_sigma_N,
              0.35 * run.drawbar_sigma_N);
}

// Noise stated at a third of the truth: chi2/dof near 9, so the covariance
// is residual-scaled, and its sigmas must be those of a fit told the true
// noise.  (The sandwich's bread was the scaled covariance, which counted
// chi2/dof twice more: sigmas 9x too wide.)
TEST(BatchFit, NoiseStatedAtAThirdGivesTheSigmasOfTheTrueNoise) {
  constexpr double kUnderstatement = 3.0;
  constexpr double kSigmaRatioTolerance = 0.3;  ///< the scale is itself estimated from 48 rows
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const test::SyntheticRun run = test::synthetic_run(truth, fjs1_spec());
  const FitResult told = fit_batch(input_for(perturbed_fjs1(), run.samples));
  std::vector<FitSample> understated = run.samples;
  for (FitSample& f : understated) {
    for (double& sd : f.sigma) sd /= kUnderstatement;
  }
  const FitResult r = fit_batch(input_for(perturbed_fjs1(), understated));
  EXPECT_NE(r.covariance_kind, CovarianceKind::kStatedNoise);
  EXPECT_GT(r.chi2_per_dof, 4.0);
  for (int i = 0; i < r.free.size(); ++i) {
    EXPECT_NEAR(r.posterior.std_si[i] / told.posterior.std_si[i], 1.0, kSigmaRatioTolerance) << r.free.path(i);
  }
}

TEST(BatchFit, TooFewSamplesOrNoChannelSaysWhatIsMissing) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  std::vector<FitSample> two = test::synthetic_run(truth, fjs1_spec()).samples;
  two.resize(2);
  try {
    fit_batch(input_for(perturbed_fjs1(), two));
    FAIL() << "two samples for three parameters must not fit";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("too few samples"), std::string::npos) << e.what();
  }
  std::vector<FitSample> blind = test::synthetic_run(truth, fjs1_spec()).samples;
  for (FitSample& s : blind) s.present = 0;
  try {
    fit_batch(input_for(perturbed_fjs1(), blind));
    FAIL() << "samples without channels must not fit";
  } catch (const FitError& e) {
    EXPECT_NE(std::string(e.what()).find("all channels missing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("torque_Nm"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_batch(input_for(perturbed_fjs1(), {})), FitError);
}

TEST(BatchFit, BadCsvRowsAreCountedAndTheFitStillRuns) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const test::SyntheticRun run = test::synthetic_run(truth, fjs1_spec());
  std::ostringstream csv;
  csv << "slip,slip_angle_deg,load_N,drawbar_N,torque_Nm,drawbar_std_N,torque_std_Nm\n";
  for (const FitSample& s : run.samples) {
    csv << s.slip << ",0," << s.load_N << "," << s.value[0] << "," << s.value[2] << "," << run.drawbar_sigma_N << ","
        << run.torque_sigma_Nm << "\n";
  }
  csv << "nan,0,65,1,1,1,1\n"
      << "0.3,0,-65,1,1,1,1\n"
      << "1.5,0,65,1,1,1,1\n";
  std::istringstream in(csv.str());
  const MeasurementTable table = parse_measurement_csv(in, "bad.csv");
  EXPECT_EQ(table.rejected.size(), 3u);
  std::vector<FitSample> samples;
  for (const Measurement& m : table.rows) samples.push_back(to_fit_sample(m));
  const FitResult r = fit_batch(input_for(perturbed_fjs1(), samples));
  EXPECT_EQ(r.samples_used, static_cast<int>(run.samples.size()));
  for (int i = 0; i < r.free.size(); ++i) EXPECT_TRUE(std::isfinite(r.params[r.free.id(i)]));
}

TEST(BatchFit, AGrossOutlierDoesNotMoveTheEstimatePastTheBounds) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  test::SyntheticRun run = test::synthetic_run(truth, fjs1_spec());
  run.samples[10].value[static_cast<std::size_t>(Channel::kTorque)] *= 5.0;
  run.samples[30].value[static_cast<std::size_t>(Channel::kDrawbar)] += 40.0 * run.drawbar_sigma_N;
  const FitResult r = fit_batch(input_for(perturbed_fjs1(), run.samples));
  EXPECT_NEAR(value(r, Param::kFrictionAngle) / kDegToRad, 37.2, test::kPhiBound_deg);
  EXPECT_NEAR(value(r, Param::kShearModulus), 0.020, test::kShearModulusBoundRel * 0.020);
}

TEST(BatchFit, IsDeterministic) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const std::vector<FitSample> samples = test::synthetic_run(truth, fjs1_spec()).samples;
  const FitResult a = fit_batch(input_for(perturbed_fjs1(), samples));
  const FitResult b = fit_batch(input_for(perturbed_fjs1(), samples));
  for (int i = 0; i < kNumParams; ++i) EXPECT_EQ(a.params.values[i], b.params.values[i]);
  EXPECT_EQ(a.total_iterations, b.total_iterations);
}

TEST(BatchFit, IdentifiableFollowsTheAccuracyTargetNotThePrior) {
  // The same data under a prior 100 times tighter or wider: the verdict is
  // about the data's 2 sigma against the target, whatever the prior's width
  // (as long as the prior adds little to the data).
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const std::vector<FitSample> samples = test::synthetic_run(truth, fjs1_spec()).samples;
  std::vector<bool> verdict;
  for (double scale : {0.1, 1.0, 10.0}) {
    FitInput in = input_for(truth, samples);
    for (double& s : in.prior.std_si) s *= scale * 10.0;
    const FitResult r = fit_batch(in);
    ASSERT_FALSE(r.failed) << r.failure;
    if (verdict.empty()) verdict = r.posterior.identifiable;
    EXPECT_EQ(r.posterior.identifiable, verdict) << "prior x " << scale * 10.0;
  }
  // A tighter target turns a verdict: K to 1 %.
  BatchFitSettings strict;
  strict.accuracy.two_sigma[static_cast<std::size_t>(Param::kShearModulus)] = AccuracyTarget{0.0, 0.01};
  const FitResult r = fit_batch(input_for(truth, samples), strict);
  EXPECT_FALSE(r.posterior.identifiable[static_cast<std::size_t>(r.free.index_of(Param::kShearModulus))]);
}

TEST(BatchFit, AnUnusedParameterIsReportedNotIdentifiable) {
  // Janosi shear: Wong's K_w does not enter the model, so the data say nothing about it.
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  ModelConfig start = perturbed_fjs1();
  start.params[Param::kPeakShearDisplacement] = 0.02;
  const FitResult r = fit_batch(
      input_for(start, test::synthetic_run(truth, fjs1_spec()).samples, "c,phi,K,soil.peak_shear_displacement"));
  const int kw = r.free.index_of(Param::kPeakShearDisplacement);
  EXPECT_FALSE(r.posterior.identifiable[static_cast<std::size_t>(kw)]);
  EXPECT_NEAR(r.posterior.std_ratio[kw], 1.0, 1e-6);  // exactly the prior
  EXPECT_TRUE(r.posterior.identifiable[static_cast<std::size_t>(r.free.index_of(Param::kShearModulus))]);
}

}  // namespace
}  // namespace wtim::estimator
