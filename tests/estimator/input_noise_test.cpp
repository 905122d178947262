// Input noise (issue 16, item 1): the total derivative of the channels with
// respect to slip, slip angle and load at the equilibrium equals finite
// differences of the equilibrium itself; the whitening reproduces the
// effective covariance; the fit's sigma covers the truth when slip is noisy
// and the noise is stated, and not when it is left out.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "synthetic_data.h"
#include "wtim/equilibrium.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/input_noise.h"
#include "wtim/estimator/noise_model.h"
#include "wtim/estimator/sample_cost.h"
#include "wtim/io/measurement_csv.h"
#include "wtim/kinematics.h"

namespace wtim::estimator {
namespace {

using test::paper_config;

// Central differences of an equilibrium solved to ~1e-10 relative: steps of
// 1e-4 in slip and in angle, 1e-3 of the load, agree to a few 1e-4 relative.
constexpr double kFiniteDifferenceRel = 2e-3;

FitSample drawbar_torque_sample(double load_N, double slip, double slip_angle_rad) {
  FitSample s;
  s.load_N = load_N;
  s.slip = slip;
  s.slip_angle_rad = slip_angle_rad;
  for (Channel c : {Channel::kDrawbar, Channel::kLateral, Channel::kTorque, Channel::kSinkage}) {
    s.set(static_cast<int>(c), 0.0);
    s.sigma[static_cast<std::size_t>(c)] = 1.0;
  }
  return s;
}

std::array<double, kNumChannels> channels_at(const ModelConfig& m, const FitSample& s, double load_N, double slip,
                                             double slip_angle_rad) {
  EquilibriumResult eq;
  EXPECT_TRUE(solve_equilibrium(m.params, m.options, load_N, slip, slip_angle_rad, {}, &eq).ok());
  return predicted_channels(m.params, m.options, eq.output, s);
}

TEST(InputNoise, TotalDerivativeEqualsFiniteDifferencesOfTheEquilibrium) {
  const ModelConfig m = paper_config("table4_fjs1_wheel_a.toml");
  const double load = 64.68, slip = 0.3, beta = 8.0 * kDegToRad;
  const FitSample s = drawbar_torque_sample(load, slip, beta);
  EquilibriumResult eq;
  ASSERT_TRUE(solve_equilibrium(m.params, m.options, load, slip, beta, {}, &eq).ok());
  InputJacobian g;
  ASSERT_TRUE(input_jacobian(m.params, m.options, s, eq.output.sinkage_m, &g));
  const std::array<double, kNumInputs> step = {1e-4, 1e-4, 1e-3 * load};
  for (int u = 0; u < kNumInputs; ++u) {
    std::array<double, 3> plus = {slip, beta, load}, minus = plus;
    plus[static_cast<std::size_t>(u)] += step[static_cast<std::size_t>(u)];
    minus[static_cast<std::size_t>(u)] -= step[static_cast<std::size_t>(u)];
    const auto yp = channels_at(m, s, plus[2], plus[0], plus[1]);
    const auto ym = channels_at(m, s, minus[2], minus[0], minus[1]);
    for (int c = 0; c < kNumChannels; ++c) {
      const auto k = static_cast<std::size_t>(c);
      const double fd = (yp[k] - ym[k]) / (2.0 * step[static_cast<std::size_t>(u)]);
      EXPECT_NEAR(g(c, u), fd, kFiniteDifferenceRel * std::max(std::abs(fd), 1e-6 * std::abs(yp[k]) + 1e-12))
          << "channel " << c << ", input " << u;
    }
  }
}

TEST(InputNoise, WhiteningFactorsTheEffectiveCovariance) {
  const ModelConfig m = paper_config("table4_fjs1_wheel_a.toml");
  FitSample s = drawbar_torque_sample(64.68, 0.4, 4.0 * kDegToRad);
  s.present = 0;
  s.set(static_cast<int>(Channel::kDrawbar), 1.0);
  s.set(static_cast<int>(Channel::kTorque), 1.0);
  s.sigma = {0.5, 0.0, 0.05, 0.0};
  s.input_sigma = {0.02, 0.5 * kDegToRad, 2.0};
  EquilibriumResult eq;
  ASSERT_TRUE(solve_equilibrium(m.params, m.options, s.load_N, s.slip, s.slip_angle_rad, {}, &eq).ok());
  InputJacobian g;
  ASSERT_TRUE(input_jacobian(m.params, m.options, s, eq.output.sinkage_m, &g));
  ResidualWhitening w;
  ASSERT_TRUE(make_whitening(s, g, &w));
  Eigen::Matrix4d expected = Eigen::Matrix4d::Identity();
  for (int i : {0, 2}) {
    for (int j : {0, 2}) {
      double v = i == j ? s.sigma[static_cast<std::size_t>(i)] * s.sigma[static_cast<std::size_t>(i)] : 0.0;
      for (int u = 0; u < kNumInputs; ++u) v += g(i, u) * g(j, u) * std::pow(s.input_sigma[static_cast<std::size_t>(u)], 2);
      expected(i, j) = v;
    }
  }
  const Eigen::Matrix4d sigma = w.chol * w.chol.transpose();
  EXPECT_LT((sigma - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((w.inv_chol * w.chol - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  // A slip error moves drawbar pull and torque together: Sigma is not diagonal.
  EXPECT_GT(std::abs(expected(0, 2)), 0.1 * std::sqrt(expected(0, 0) * expected(2, 2)));
}

TEST(InputNoise, WithoutInputNoiseTheCostIsTheUnwhitenedOne) {
  const ModelConfig m = paper_config("table4_fjs1_wheel_a.toml");
  const FreeParameters free = FreeParameters::parse("c,phi,K");
  FitSample s = drawbar_torque_sample(64.68, 0.3, 0.0);
  s.value = {3.0, 0.0, 1.0, 0.02};
  ResidualWhitening inactive;
  EXPECT_FALSE(whiten_sample(m.params, m.options, s, 0.01, &inactive));
  std::unique_ptr<ceres::CostFunction> plain(make_sample_cost(m.params, m.options, free, s, {}));
  std::unique_ptr<ceres::CostFunction> with(make_sample_cost(m.params, m.options, free, s, {}, &inactive));
  const double theta[3] = {800.0, 37.2 * kDegToRad, 0.02};
  const double h = 0.01;
  const double* blocks[2] = {theta, &h};
  std::array<double, kSampleResiduals> a{}, b{};
  ASSERT_TRUE(plain->Evaluate(blocks, a.data(), nullptr));
  ASSERT_TRUE(with->Evaluate(blocks, b.data(), nullptr));
  EXPECT_EQ(a, b);
}

TEST(InputNoise, SlipSigmaFromSpeedsIsTheDerivativeOfEq20) {
  const double r = 0.092, omega = 2.0, v = 0.13, so = 0.01, sv = 0.002;
  const double d = 1e-7;
  const double ds_domega = (slip_from_speeds(omega + d, v, r) - slip_from_speeds(omega - d, v, r)) / (2 * d);
  const double ds_dv = (slip_from_speeds(omega, v + d, r) - slip_from_speeds(omega, v - d, r)) / (2 * d);
  EXPECT_NEAR(slip_sigma_from_speeds(omega, v, r, so, sv), std::hypot(ds_domega * so, ds_dv * sv), 1e-9);
  // Skid (r omega < v) takes the other branch of eq 20.
  const double ds_dv_skid = (slip_from_speeds(1.0, v + d, r) - slip_from_speeds(1.0, v - d, r)) / (2 * d);
  EXPECT_NEAR(slip_sigma_from_speeds(1.0, v, r, 0.0, sv), std::abs(ds_dv_skid) * sv, 1e-9);
  EXPECT_NEAR(slip_angle_sigma_from_velocity(0.3, -0.4, 0.01), 0.01 / 0.5, 1e-12);
  EXPECT_EQ(slip_angle_sigma_from_velocity(0.0, 0.0, 0.01), 0.0);
}

TEST(InputNoise, CsvColumnsAndNoiseKeysResolvePerRow) {
  std::istringstream csv(
      "slip,load_N,drawbar_N,omega_rad_s,ground_speed_m_s,slip_std,ground_speed_std_m_s,load_std_N,slip_angle_std_deg\n"
      "0.3,60,5,2,0.1288,0.01,,1.5,0.5\n"
      "0.3,60,5,2,0.1288,,0.002,,\n"
      "0.3,60,5,2,0.1288,0,,,\n"
      "0.3,60,5,2,0.1288,,-1,,\n"
      "0.3,60,5,2,0.1288,,,,nan\n");
  const MeasurementTable t = parse_measurement_csv(csv, "in.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  ASSERT_EQ(t.rejected.size(), 3u);
  EXPECT_NE(t.rejected[0].reason.find("in.csv:4: column 'slip_std' has 0, not > 0"), std::string::npos)
      << t.rejected[0].reason;
  EXPECT_NE(t.rejected[1].reason.find("column 'ground_speed_std_m_s' has -1"), std::string::npos);
  EXPECT_NE(t.rejected[2].reason.find("column 'slip_angle_std_deg' has 'nan'"), std::string::npos);
  NoiseConfig noise;
  noise.input.load_std_N = 0.7;
  const FitSample a = to_fit_sample(t.rows[0], noise, 0.092);
  EXPECT_EQ(a.input_sigma[static_cast<std::size_t>(Input::kSlip)], 0.01);
  EXPECT_EQ(a.input_sigma[static_cast<std::size_t>(Input::kLoad)], 1.5);
  EXPECT_NEAR(a.input_sigma[static_cast<std::size_t>(Input::kSlipAngle)], 0.5 * kDegToRad, 1e-15);
  const FitSample b = to_fit_sample(t.rows[1], noise, 0.092);
  EXPECT_NEAR(b.input_sigma[static_cast<std::size_t>(Input::kSlip)],
              slip_sigma_from_speeds(2.0, 0.1288, 0.092, 0.0, 0.002), 1e-15);
  EXPECT_EQ(b.input_sigma[static_cast<std::size_t>(Input::kLoad)], 0.7);  // from [noise]
  // A speed sigma for a row without both speeds cannot become a slip sigma.
  Measurement no_speeds = t.rows[1];
  no_speeds.ground_speed_m_s.reset();
  try {
    to_fit_sample(no_speeds, noise, 0.092);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ground_speed_std_m_s"), std::string::npos) << e.what();
  }
}

// --- Coverage under slip noise -------------------------------------------

test::SyntheticSpec fjs1_slip_noise_spec(double slip_std, bool state, unsigned seed) {
  test::SyntheticSpec s;
  s.loads_N = {50.0, 65.0, 80.0};
  s.slips = test::slip_range(0.05, 0.8, 0.05);
  s.slip_noise_std = slip_std;
  s.state_input_sigma = state;
  s.seed = seed;
  return s;
}

struct Coverage {
  double rms_z = 0.0;         ///< over seeds and over c, phi and K of (estimate - truth) / sigma
  double mean_chi2_per_dof = 0.0;
  int not_stated = 0;         ///< fits whose covariance does not rest on the stated noise
};

Coverage coverage(double slip_std, bool state, int seeds) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const FreeParameters free = FreeParameters::parse("c,phi,K");
  Coverage out;
  double sum = 0.0;
  int n = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    FitInput in;
    in.model = truth;
    in.free = free;
    in.prior = weak_prior(free, truth.params);
    in.samples = test::synthetic_run(truth, fjs1_slip_noise_spec(slip_std, state, static_cast<unsigned>(seed))).samples;
    const FitResult r = fit_batch(in);
    EXPECT_FALSE(r.failed) << r.failure;
    if (state) {
      EXPECT_EQ(r.samples_with_input_noise, r.samples_used);
    }
    out.mean_chi2_per_dof += r.chi2_per_dof / seeds;
    out.not_stated += r.covariance_kind != CovarianceKind::kStatedNoise ? 1 : 0;
    for (int i = 0; i < free.size(); ++i) {
      const double z = (r.params[free.id(i)] - truth.params[free.id(i)]) / r.posterior.std_si[i];
      sum += z * z;
      ++n;
    }
  }
  out.rms_z = std::sqrt(sum / n);
  return out;
}

// 30 seeds x 3 parameters: with independent z the RMS lies in [0.77, 1.21]
// with 99.9 % probability (chi-square, 90 dof).  The parameters of one seed
// are correlated (c and phi at -0.9), which widens it; the bounds below are
// that interval widened by half its half-width.
constexpr int kCoverageSeeds = 30;
constexpr double kRmsZLow = 0.66, kRmsZHigh = 1.32;
// The mean chi2/dof of 30 fits of 96 values: standard error sqrt(2/93/30) =
// 0.027, so +-0.09 is its 99.9 % interval.
constexpr double kMeanChi2Tolerance = 0.09;

// Measured over 100 seeds (slip noise 0.02): stated, RMS z 0.99 and mean
// chi2/dof 1.01; left out, chi2/dof 1.75, 69 of 100 fits inflated by it.
TEST(InputNoise, StatedSlipNoiseGivesSigmasThatCoverTheTruth) {
  const Coverage c = coverage(0.02, true, kCoverageSeeds);
  EXPECT_GT(c.rms_z, kRmsZLow);
  EXPECT_LT(c.rms_z, kRmsZHigh);
  EXPECT_NEAR(c.mean_chi2_per_dof, 1.0, kMeanChi2Tolerance);
}

TEST(InputNoise, UnstatedSlipNoiseShowsInChiSquareAndTheCovarianceSaysSo) {
  // The same data with the slip noise left out: the residuals are wider
  // than the stated output noise allows, and the report says that its
  // covariance was scaled by chi2/dof (or replaced by the sandwich) rather
  // than resting on the noise.
  const Coverage c = coverage(0.02, false, kCoverageSeeds);
  EXPECT_GT(c.mean_chi2_per_dof, 1.0 + 3.0 * kMeanChi2Tolerance);
  EXPECT_GT(c.not_stated, kCoverageSeeds / 2);
}

// The effective-variance whitening is the first-order, profile form of the
// exact errors-in-variables fit (latent slip and load per sample).  Measured
// over 30 seeds (slip noise 0.02, load noise 2 N): the two estimates differ
// by 0.25-0.37 sigma RMS (at most 0.56), their sigmas by at most 6 %, and
// both cover the truth alike (RMS z 0.77-0.93 and 0.78-0.89).  Two
// estimators of one dataset differ; the bound is on their RMS difference.
constexpr int kEivSeeds = 8;
constexpr double kEivRmsDifferenceSigmas = 0.5;
constexpr double kEivSigmaRatio = 0.1;

TEST(InputNoise, EffectiveVarianceAgreesWithTheErrorsInVariablesReference) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const FreeParameters free = FreeParameters::parse("c,phi,K");
  std::array<double, 3> sum_sq{};
  for (int seed = 1; seed <= kEivSeeds; ++seed) {
    test::SyntheticSpec spec = fjs1_slip_noise_spec(0.02, true, static_cast<unsigned>(seed));
    spec.load_noise_std_N = 2.0;
    FitInput in;
    in.model = truth;
    in.free = free;
    in.prior = weak_prior(free, truth.params);
    in.samples = test::synthetic_run(truth, spec).samples;
    BatchFitSettings eiv_settings;
    eiv_settings.input_noise = InputNoiseMethod::kErrorsInVariables;
    const FitResult ev = fit_batch(in);
    const FitResult eiv = fit_batch(in, eiv_settings);
    ASSERT_FALSE(ev.failed) << ev.failure;
    ASSERT_FALSE(eiv.failed) << eiv.failure;
    EXPECT_EQ(eiv.input_noise_method, InputNoiseMethod::kErrorsInVariables);
    for (int i = 0; i < free.size(); ++i) {
      const double s = eiv.posterior.std_si[i];
      const double d = (ev.params[free.id(i)] - eiv.params[free.id(i)]) / s;
      sum_sq[static_cast<std::size_t>(i)] += d * d;
      EXPECT_NEAR(ev.posterior.std_si[i] / s, 1.0, kEivSigmaRatio) << free.path(i) << " seed " << seed;
    }
  }
  for (int i = 0; i < free.size(); ++i) {
    EXPECT_LT(std::sqrt(sum_sq[static_cast<std::size_t>(i)] / kEivSeeds), kEivRmsDifferenceSigmas) << free.path(i);
  }
}

}  // namespace
}  // namespace wtim::estimator
