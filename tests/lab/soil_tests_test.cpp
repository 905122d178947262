// wtim soil-tests' fits on synthetic plate-sinkage and shear data generated
// from known parameters with seeded noise: the truth is recovered within
// sigma-based bounds; one plate width makes k_c and k_phi not separable
// (reported without a value); bad rows are rejected with line, column and
// value; the [soil] snippet and the whole config read back through the
// project's strict config reader.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "wtim/config/model_config.h"
#include "wtim/estimator/estimator_config.h"
#include "wtim/lab/soil_test_report.h"

namespace wtim::lab {
namespace {

/// A recovered value must lie within this many of its own sigmas of the truth
/// (4 sigma: a seeded test that still fails on a biased estimator).
constexpr double kSigmas = 4.0;

struct Soil {
  double k_c = 1370.0, k_phi = 814000.0, n = 1.0;  // FJS-1-like (the paper's Table III)
  double c = 800.0, phi_deg = 37.2, K = 0.018;     // [Pa], [deg], [m]
  double K_r = 0.6, K_w = 0.008;                   // Wong
};

std::vector<PlateReading> plates(const Soil& s, std::vector<double> widths, double noise_Pa, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise_Pa);
  std::vector<PlateReading> out;
  for (double b : widths) {
    for (double z = 0.005; z <= 0.0501; z += 0.005) {
      PlateReading r;
      r.plate_width_m = b;
      r.sinkage_m = z;
      r.pressure_Pa = (s.k_c / b + s.k_phi) * std::pow(z, s.n) + g(rng);
      out.push_back(r);
    }
  }
  return out;
}

std::vector<ShearReading> shear_curves(const Soil& s, bool wong, double noise_Pa, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise_Pa);
  std::vector<ShearReading> out;
  for (double sigma_n : {5e3, 10e3, 20e3, 30e3}) {
    const double tau_max = s.c + sigma_n * std::tan(s.phi_deg * kDegToRad);
    for (double j = 0.0; j <= 0.0601; j += 0.002) {
      ShearReading r;
      r.normal_stress_Pa = sigma_n;
      r.shear_displacement_m = j;
      r.shear_stress_Pa = (wong ? wong_shear(tau_max, j, s.K_r, s.K_w) : janosi_shear(tau_max, j, s.K)) + g(rng);
      out.push_back(r);
    }
  }
  return out;
}

void expect_recovered(const ParamEstimate& e, double truth) {
  ASSERT_TRUE(e.value && e.std) << param_info(e.id).path << " " << e.note;
  EXPECT_TRUE(e.identifiable) << param_info(e.id).path;
  EXPECT_GT(*e.std, 0.0) << param_info(e.id).path;
  EXPECT_LE(std::abs(*e.value - truth), kSigmas * *e.std)
      << param_info(e.id).path << " = " << *e.value << " +- " << *e.std << ", truth " << truth;
  EXPECT_LT(*e.std, 0.5 * std::abs(truth)) << param_info(e.id).path << ": sigma too wide to mean anything";
}

TEST(PlateSinkage, TwoWidthsRecoverKcKphiAndN) {
  const Soil s;
  const PlateSinkageFit f = fit_plate_sinkage(plates(s, {0.05, 0.10}, 300.0, 1));
  EXPECT_TRUE(f.separable);
  EXPECT_EQ(f.widths_m.size(), 2u);
  expect_recovered(f.k_c, s.k_c);
  expect_recovered(f.k_phi, s.k_phi);
  expect_recovered(f.n, s.n);
  EXPECT_TRUE(f.quality.converged) << f.quality.solver_message;
  EXPECT_NEAR(f.quality.rms_Pa, 300.0, 0.3 * 300.0);  // the residual is the noise
}

TEST(PlateSinkage, SigmaShrinksAsTheNoiseDoes) {
  const Soil s;
  const PlateSinkageFit loud = fit_plate_sinkage(plates(s, {0.05, 0.10}, 600.0, 2));
  const PlateSinkageFit quiet = fit_plate_sinkage(plates(s, {0.05, 0.10}, 60.0, 2));
  EXPECT_NEAR(*loud.k_c.std / *quiet.k_c.std, 10.0, 2.0);  // linear in the noise near the optimum
}

TEST(PlateSinkage, GivenSigmaColumnIsUsedAndChi2IsNearOne) {
  const Soil s;
  std::vector<PlateReading> rs = plates(s, {0.05, 0.10}, 300.0, 3);
  for (PlateReading& r : rs) r.pressure_std_Pa = 300.0;
  const PlateSinkageFit f = fit_plate_sinkage(rs);
  EXPECT_EQ(f.quality.sigma, SigmaSource::kColumn);
  EXPECT_NEAR(f.quality.chi2_per_dof, 1.0, 0.6);
  expect_recovered(f.k_phi, s.k_phi);
}

TEST(PlateSinkage, OneWidthReportsKcAndKphiAsNotSeparable) {
  const Soil s;
  const double b = 0.05;
  const PlateSinkageFit f = fit_plate_sinkage(plates(s, {b}, 300.0, 4));
  EXPECT_FALSE(f.separable);
  for (const ParamEstimate* e : {&f.k_c, &f.k_phi}) {
    EXPECT_FALSE(e->identifiable);
    EXPECT_FALSE(e->value.has_value()) << "a confident number where the data cannot tell";
    EXPECT_NE(e->note.find("not separable"), std::string::npos) << e->note;
  }
  // What one width does determine: k_c / b + k_phi, and n.
  const double k_eq = s.k_c / b + s.k_phi;
  EXPECT_LE(std::abs(f.k_equivalent - k_eq), kSigmas * f.k_equivalent_std);
  expect_recovered(f.n, s.n);
  const nlohmann::json j = soil_tests_json(SoilTestReport{std::nullopt, std::nullopt, f, std::nullopt, {}, {}, std::nullopt, {}});
  EXPECT_TRUE(j["params"]["soil.k_c"]["value"].is_null());
  EXPECT_FALSE(j["params"]["soil.k_phi"]["identifiable"].get<bool>());
}

TEST(PlateSinkage, OneAbsurdReadingIsSetAsideNotFitted) {
  const Soil s;
  std::vector<PlateReading> rs = plates(s, {0.05, 0.10}, 300.0, 4);
  for (std::size_t i = 0; i < rs.size(); ++i) rs[i].line = static_cast<int>(i) + 2;
  PlateReading absurd = rs[4];
  absurd.pressure_Pa = 1e6;  // among 5-45 kPa
  absurd.line = 99;
  rs.push_back(absurd);
  const PlateSinkageFit f = fit_plate_sinkage(rs);
  EXPECT_TRUE(f.quality.converged) << f.quality.solver_message;
  EXPECT_EQ(f.quality.outlier_lines, std::vector<int>{99});
  expect_recovered(f.k_c, s.k_c);
  expect_recovered(f.k_phi, s.k_phi);
  expect_recovered(f.n, s.n);
  EXPECT_EQ(f.quality.dof, static_cast<int>(rs.size()) - 1 - 3) << "the outlier leaves the dof";
}

TEST(ShearTest, OneAbsurdReadingIsSetAsideNotFitted) {
  const Soil s;
  std::vector<ShearReading> rs = shear_curves(s, false, 150.0, 5);
  for (std::size_t i = 0; i < rs.size(); ++i) rs[i].line = static_cast<int>(i) + 2;
  rs[40].shear_stress_Pa = 1e6;
  const ShearTestFit f = fit_shear_test(rs, ShearLaw::kJanosi);
  EXPECT_EQ(f.quality.outlier_lines, std::vector<int>{42});
  expect_recovered(f.params[0], s.c);
  expect_recovered(f.params[1], s.phi_deg);
  expect_recovered(f.params[2], s.K);
}

TEST(SoilTestReport, AValueOutsideItsPhysicalBoundsIsNoResult) {
  SoilTestReport r;
  r.plate = fit_plate_sinkage(plates(Soil{}, {0.05, 0.10}, 300.0, 6));
  EXPECT_TRUE(implausible_results(r).empty());
  r.plate->n.value = 3.5;  // the table bounds n to [0.2, 2]
  const std::vector<std::string> why = implausible_results(r);
  ASSERT_EQ(why.size(), 1u);
  EXPECT_NE(why[0].find("soil.sinkage_exponent = 3.5 is outside its physical bounds [0.2, 2]"), std::string::npos)
      << why[0];
  r.plate->quality.converged = false;
  EXPECT_EQ(implausible_results(r).size(), 2u);
}

TEST(SoilTestReport, AValueOutsideThePlausibleRangeIsAWarningNotAFailure) {
  SoilTestReport r;
  r.plate = fit_plate_sinkage(plates(Soil{}, {0.05, 0.10}, 300.0, 6));
  EXPECT_TRUE(outside_plausible_range(r).empty());
  r.plate->k_c.value = -2.7e5;  // the CMU plates' k_c: within the bounds, below the plausible -1e5
  const std::vector<std::string> warn = outside_plausible_range(r);
  ASSERT_EQ(warn.size(), 1u);
  EXPECT_NE(warn[0].find("soil.k_c = -270000 lies outside the plausible range [-100000, 1e+06]"), std::string::npos)
      << warn[0];
  EXPECT_TRUE(implausible_results(r).empty()) << "still a result";
  EXPECT_EQ(soil_tests_json(r)["implausible"].size(), 1u);
}

TEST(ShearTest, JanosiCurvesRecoverCPhiAndK) {
  const Soil s;
  const ShearTestFit f = fit_shear_test(shear_curves(s, false, 150.0, 5), ShearLaw::kJanosi);
  ASSERT_EQ(f.params.size(), 3u);
  expect_recovered(f.params[0], s.c);
  expect_recovered(f.params[1], s.phi_deg);
  expect_recovered(f.params[2], s.K);
  EXPECT_EQ(f.curves.size(), 4u);
  // The envelope of the peaks sits close to the truth too (the curves saturate by j = 3 K).
  EXPECT_NEAR(*f.envelope.friction_angle.value, s.phi_deg, 1.0);
}

TEST(ShearTest, WongCurvesRecoverKrAndKw) {
  const Soil s;
  const ShearTestFit f = fit_shear_test(shear_curves(s, true, 150.0, 6), ShearLaw::kWong);
  ASSERT_EQ(f.params.size(), 4u);
  expect_recovered(f.params[0], s.c);
  expect_recovered(f.params[1], s.phi_deg);
  expect_recovered(f.params[2], s.K_r);
  expect_recovered(f.params[3], s.K_w);
}

TEST(ShearTest, OneNormalStressIsRefusedWithTheReason) {
  std::vector<ShearReading> rs = shear_curves(Soil{}, false, 150.0, 7);
  rs.erase(std::remove_if(rs.begin(), rs.end(), [](const ShearReading& r) { return r.normal_stress_Pa != 5e3; }),
           rs.end());
  try {
    fit_shear_test(rs, ShearLaw::kJanosi);
    FAIL() << "one curve cannot give c and phi";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("c and phi need >= 2"), std::string::npos) << e.what();
  }
}

TEST(SoilTestCsv, BadRowsAreRejectedWithLineColumnAndValue) {
  std::istringstream in(
      "plate_width_m,sinkage_m,pressure_Pa\n"
      "0.05,0.01,12000\n"
      "0.05,abc,13000\n"    // line 3: not a number
      "-0.05,0.02,14000\n"  // line 4: negative width
      "0.05,0.03\n"         // line 5: too few cells
      "0.05,0.04,nan\n"     // line 6: not finite
      "0.10,0.02,15000\n");
  const PlateTable t = parse_plate_csv(in, "plates.csv");
  EXPECT_EQ(t.rows.size(), 2u);
  ASSERT_EQ(t.rejected.size(), 4u);
  EXPECT_EQ(t.rejected[0].line, 3);
  EXPECT_NE(t.rejected[0].reason.find("column 'sinkage_m' has 'abc'"), std::string::npos) << t.rejected[0].reason;
  EXPECT_NE(t.rejected[1].reason.find("column 'plate_width_m' has -0.05, must be > 0"), std::string::npos)
      << t.rejected[1].reason;
  EXPECT_NE(t.rejected[2].reason.find("line 5: has 2 cells"), std::string::npos) << t.rejected[2].reason;
  EXPECT_NE(t.rejected[3].reason.find("'pressure_Pa' has 'nan'"), std::string::npos) << t.rejected[3].reason;
}

// Issue 14, item 3: a plate of 1e-200 m passed "> 0" and crashed the fit.
TEST(SoilTestCsv, ValuesOutsideThePhysicalRangeAreRejectedWithTheRange) {
  std::istringstream in(
      "plate_width_m,sinkage_m,pressure_Pa\n"
      "1e-200,0.01,12000\n"
      "0.05,0.02,1e12\n"
      "0.05,0.03,14000\n");
  const PlateTable t = parse_plate_csv(in, "plates.csv");
  EXPECT_EQ(t.rows.size(), 1u);
  ASSERT_EQ(t.rejected.size(), 2u);
  EXPECT_NE(t.rejected[0].reason.find("column 'plate_width_m' has 1e-200, outside the physical range [0.001, 10]"),
            std::string::npos)
      << t.rejected[0].reason;
  EXPECT_NE(t.rejected[1].reason.find("'pressure_Pa' has 1e12, outside the physical range"), std::string::npos)
      << t.rejected[1].reason;
}

TEST(SoilTestCsv, HeaderErrorsNameTheColumn) {
  std::istringstream unknown("normal_stress_Pa,shear_displacement_m,shear_stres_Pa\n1,2,3\n");
  EXPECT_THROW(
      {
        try {
          parse_shear_csv(unknown, "shear.csv");
        } catch (const std::runtime_error& e) {
          EXPECT_NE(std::string(e.what()).find("unknown column 'shear_stres_Pa'"), std::string::npos) << e.what();
          throw;
        }
      },
      std::runtime_error);
  std::istringstream missing("normal_stress_Pa,shear_displacement_m\n1,2\n");
  EXPECT_THROW(parse_shear_csv(missing, "shear.csv"), std::runtime_error);
}

SoilTestReport full_report() {
  const Soil s;
  SoilTestReport r;
  r.plate = fit_plate_sinkage(plates(s, {0.05, 0.10}, 300.0, 8));
  r.shear = fit_shear_test(shear_curves(s, false, 150.0, 9), ShearLaw::kJanosi);
  r.prior_params = {Param::kCohesion, Param::kFrictionAngle, Param::kShearModulus};
  return r;
}

TEST(SoilTestReport, ConfigFromBaseReadsBackWithTheFittedSoilAndPriors) {
  const SoilTestReport r = full_report();
  const std::string base = std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml";
  const ConfigReader reader = ConfigReader::from_string(soil_config_from_base(r, base), "soil-tests output");
  const ModelConfig m = read_model_config(reader);
  const estimator::Prior prior =
      estimator::read_prior(reader, estimator::FreeParameters::parse("c,phi,K"), m.params, nullptr);
  estimator::read_noise_config(reader);
  reader.reject_unknown();
  EXPECT_DOUBLE_EQ(m.params[Param::kCohesion], *r.shear->params[0].value);
  EXPECT_DOUBLE_EQ(m.params[Param::kKphi], *r.plate->k_phi.value);
  EXPECT_DOUBLE_EQ(prior.std_si[0], *r.shear->params[0].std);
  EXPECT_NEAR(prior.std_si[1], *r.shear->params[1].std * kDegToRad, 1e-15);
  EXPECT_NE(prior.source.find("config [priors]"), std::string::npos);
}

TEST(SoilTestReport, PlatePriorsServeAFitThatHoldsThePressureLawFixed) {
  // soil-tests writes k_c, k_phi and n priors; a fit of c, phi and K alone
  // must still read that config (they are known keys, with no effect), and
  // a fit that frees them takes them.
  SoilTestReport r = full_report();
  r.prior_params = {Param::kKc, Param::kKphi, Param::kSinkageExponent};
  const std::string base = std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml";
  const std::string text = soil_config_from_base(r, base);
  {
    const ConfigReader reader = ConfigReader::from_string(text, "soil-tests output");
    const ModelConfig m = read_model_config(reader);
    const estimator::FreeParameters free = estimator::FreeParameters::parse("c,phi,K");
    const estimator::Prior prior = estimator::read_prior(reader, free, m.params, nullptr);
    estimator::read_noise_config(reader);
    EXPECT_NO_THROW(reader.reject_unknown());
    EXPECT_EQ(prior.source, "weak default") << "a prior on a fixed parameter has no effect";
  }
  const ConfigReader reader = ConfigReader::from_string(text, "soil-tests output");
  const ModelConfig m = read_model_config(reader);
  const estimator::FreeParameters free = estimator::FreeParameters::parse("c,phi,K,soil.k_phi");
  const estimator::Prior prior = estimator::read_prior(reader, free, m.params, nullptr);
  EXPECT_DOUBLE_EQ(prior.std_si[3], *r.plate->k_phi.std);
  // Still checked when fixed: a std <= 0 is an error whatever is free.
  const ConfigReader bad = ConfigReader::from_string(
      "[priors.soil.k_c]\nmean = 1.0\nstd = 0.0\n", "bad priors");
  EXPECT_THROW(estimator::read_prior(bad, estimator::FreeParameters::parse("c,phi,K"), m.params, nullptr), ConfigError);
}

TEST(SoilTestReport, SnippetHasEveryDeterminedKeyWithItsSigma) {
  const SoilTestReport r = full_report();
  const std::string snippet = soil_toml_snippet(r);
  for (const char* key : {"k_c = ", "k_phi = ", "sinkage_exponent = ", "cohesion = ", "friction_angle_deg = ",
                          "shear_modulus = ", "soil.cohesion = { mean = "}) {
    EXPECT_NE(snippet.find(key), std::string::npos) << key << "\n" << snippet;
  }
  EXPECT_NO_THROW(toml::parse(snippet)) << snippet;
}

}  // namespace
}  // namespace wtim::lab
