// Input noise (issue 16, item 1): the total derivative of the channels with
// respect to slip, slip angle and load at the equilibrium equals finite
// differences of the equilibrium itself; the whitening reproduces the
// effective covariance; the fit's sigma covers the truth when slip is noisy
// and the noise is stated, and not when it is left out.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "estimator_cases.h"
#include "synthetic_data.h"
#include "wtim/equilibrium.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/input_noise.h"
#include "wtim/estimator/noise_model.h"
#include "wtim/estimator/sample_cost.h"
#include "wtim/estimator/window_solver.h"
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
      // Slip and slip angle; the load's sigma is the equilibrium residual's.
      for (int u : {static_cast<int>(Input::kSlip), static_cast<int>(Input::kSlipAngle)}) {
        v += g(i, u) * g(j, u) * std::pow(s.input_sigma[static_cast<std::size_t>(u)], 2);
      }
      expected(i, j) = v;
    }
  }
  const Eigen::Matrix4d sigma = w.chol * w.chol.transpose();
  EXPECT_LT((sigma - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((w.inv_chol * w.chol - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  // A slip error moves drawbar pull and torque together: Sigma is not diagonal.
  EXPECT_GT(std::abs(expected(0, 2)), 0.1 * std::sqrt(expected(0, 0) * expected(2, 2)));
}

// A load sigma softens the equilibrium residual instead of entering the
// effective variance.  Eliminating the latent sinkage (marginal_quadratic's
// Schur complement) must then give the information of the total derivative
// under the effective variance of the load, J^T (R + g g^T sigma_0^2)^-1 J:
// the same first-order information, with the load now exact in the solve.
TEST(InputNoise, ASoftEquilibriumProfilesToTheLoadsEffectiveVariance) {
  const ModelConfig m = paper_config("table4_fjs1_wheel_a.toml");
  const FitModel fm{m.params, m.options, FreeParameters::parse("c,phi,K"), {}};
  FitSample s = drawbar_torque_sample(64.68, 0.35, 0.0);
  s.present = 0;
  s.set(static_cast<int>(Channel::kDrawbar), 0.0);
  s.set(static_cast<int>(Channel::kTorque), 0.0);
  s.sigma = {0.5, 0.0, 0.05, 0.0};
  s.input_sigma[static_cast<std::size_t>(Input::kLoad)] = 2.0;
  EquilibriumResult eq;
  ASSERT_TRUE(solve_equilibrium(m.params, m.options, s.load_N, s.slip, s.slip_angle_rad, {}, &eq).ok());
  const std::array<double, kNumChannels> pred = predicted_channels(m.params, m.options, eq.output, s);
  s.value = pred;  // residuals 0: Huber is linear there
  const double theta[3] = {m.params[Param::kCohesion], m.params[Param::kFrictionAngle],
                           m.params[Param::kShearModulus]};
  double h = eq.output.sinkage_m;
  ResidualWhitening w;
  ASSERT_TRUE(whiten_sample(m.params, m.options, s, h, &w));
  const MarginalQuadratic q = marginal_quadratic(fm, &s, 1, theta, &h, nullptr, &w);
  ASSERT_EQ(q.failed, 0);

  std::unique_ptr<ceres::CostFunction> cost(make_sample_cost(m.params, m.options, fm.free, s, {}, &w));
  Eigen::Matrix<double, kSampleResiduals, 3, Eigen::RowMajor> j_theta;
  Eigen::Matrix<double, kSampleResiduals, 1> j_h, r;
  const double* blocks[2] = {theta, &h};
  double* jacobians[2] = {j_theta.data(), j_h.data()};
  ASSERT_TRUE(cost->Evaluate(blocks, r.data(), jacobians));
  const double sigma0 = equilibrium_sigma_N(s, {});
  EXPECT_GT(sigma0, 2.0);
  // Unscaled derivatives of F_z (row 0) and of drawbar pull and torque.
  const Eigen::RowVector3d dfz_dtheta = j_theta.row(0) * sigma0;
  const double dfz_dh = j_h(0) * sigma0;
  Eigen::Matrix<double, 2, 3> total;
  Eigen::Vector2d g;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  const int rows[2] = {1 + static_cast<int>(Channel::kDrawbar), 1 + static_cast<int>(Channel::kTorque)};
  for (int a = 0; a < 2; ++a) {
    const double sc = s.sigma[static_cast<std::size_t>(rows[a] - 1)];
    total.row(a) = j_theta.row(rows[a]) * sc - (j_h(rows[a]) * sc / dfz_dh) * dfz_dtheta;
    g(a) = j_h(rows[a]) * sc / dfz_dh;
    cov(a, a) = sc * sc;
  }
  cov += g * g.transpose() * sigma0 * sigma0;
  const Eigen::Matrix3d expected = total.transpose() * cov.inverse() * total;
  EXPECT_LT((q.information - expected).norm(), 1e-8 * expected.norm());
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

// The exact errors-in-variables fit solves and says so; its agreement with
// the effective variance over seeds is in input_noise_coverage_test.cpp
// (slow, out of the sanitizer run).
TEST(InputNoise, ErrorsInVariablesSolvesOneNoisyRun) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  test::SyntheticSpec spec = test::fjs1_slip_noise_spec(0.02, true, 1, 0.15);
  spec.load_noise_std_N = 2.0;
  const FitInput in = test::at_truth_input(truth, spec);
  const test::EffectiveAndExact r = test::fit_ev_and_eiv(in);
  ASSERT_FALSE(r.ev.failed) << r.ev.failure;
  ASSERT_FALSE(r.eiv.failed) << r.eiv.failure;
  EXPECT_EQ(r.eiv.input_noise_method, InputNoiseMethod::kErrorsInVariables);
  // Two estimators of one dataset: within a sigma of each other (the seed
  // sweep bounds their RMS difference at 0.5 sigma).
  for (int i = 0; i < in.free.size(); ++i) {
    EXPECT_NEAR(r.ev.params[in.free.id(i)], r.eiv.params[in.free.id(i)], r.eiv.posterior.std_si[i])
        << in.free.path(i);
  }
}

}  // namespace
}  // namespace wtim::estimator
