// The lab's fast tests: the catalogue, the residual analysis on data whose
// answer is known, and compare (no fit) on exact and on biased data.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "synthetic.h"
#include "wtim/config/hardware_facts.h"
#include "wtim/lab/catalogue.h"
#include "wtim/lab/diagnose.h"
#include "wtim/lab/report_json.h"
#include "wtim/lab/residuals.h"

namespace wtim::lab {
namespace {

ModelConfig paper_wheel_a() {
  return load_model_config(std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml");
}

TEST(Catalogue, HasThePapersFourAndEveryRegisteredEffect) {
  std::set<std::string> names;
  for (const LabEffect& e : effect_catalogue()) {
    names.insert(e.name);
    EXPECT_FALSE(e.description.empty()) << e.name;
    EXPECT_FALSE(e.source.empty()) << e.name;
    EXPECT_FALSE(e.switched_by.empty()) << e.name;
  }
  for (const char* n : {"grousers", "sidewalls", "wong_shear", "anisotropic_shear"}) EXPECT_EQ(names.count(n), 1u) << n;
  RegisteredEffects::for_each([&names](auto effect, int, int) { EXPECT_EQ(names.count(decltype(effect)::kName), 1u); });
  EXPECT_EQ(names.size(), 4u + static_cast<std::size_t>(RegisteredEffects::kCount));
}

TEST(Catalogue, EveryHardwareFactRulesOutAnEffectOfTheCatalogue) {
  for (const HardwareFact& f : kHardwareFacts) {
    EXPECT_NE(find_effect(f.contradicts), nullptr) << "hardware." << f.key << " names " << f.contradicts;
  }
  // A fact must be a boolean; a table of them reads back.
  EXPECT_EQ(read_hardware_facts(ConfigReader::from_string("[hardware]\nsmooth_wheel = true\n", "c.toml")).size(), 1u);
  EXPECT_THROW(read_hardware_facts(ConfigReader::from_string("[hardware]\nsmooth_wheel = 1\n", "c.toml")), ConfigError);
}

TEST(Catalogue, EnableSwitchesExactlyThatEffect) {
  const ModelConfig base = paper_wheel_a();
  for (const LabEffect& e : effect_catalogue()) {
    ASSERT_FALSE(e.is_enabled(base)) << e.name;
    ModelConfig m = base;
    e.enable(&m);
    EXPECT_TRUE(e.is_enabled(m)) << e.name;
    for (const LabEffect& other : effect_catalogue()) {
      if (other.name != e.name) {
        EXPECT_FALSE(other.is_enabled(m)) << e.name << " switched " << other.name;
      }
    }
    EXPECT_TRUE(validate_params(m.params, m.options).ok()) << e.name;
  }
}

TEST(Catalogue, CandidateFreeReplacesJanosiKUnderWong) {
  const estimator::FreeParameters base = estimator::FreeParameters::parse("c,phi,K");
  const estimator::FreeParameters f = candidate_free(base, *find_effect("wong_shear"));
  EXPECT_EQ(f.index_of(Param::kShearModulus), -1);
  EXPECT_GE(f.index_of(Param::kResidualShearRatio), 0);
  EXPECT_GE(f.index_of(Param::kPeakShearDisplacement), 0);
  EXPECT_EQ(f.size(), 4);
}

TEST(Compare, ExactDataHasZeroResidualAndUnitR2) {
  const ModelConfig m = paper_wheel_a();
  std::vector<estimator::FitSample> s = test::synthesize(m, {}, {1e-9, 1e-9, 1e-9, 1e-9}, 1);
  ASSERT_GT(s.size(), 30u);
  const ResidualAnalysis a = analyse_residuals(s, evaluate_samples(m, s));
  EXPECT_EQ(a.evaluated, a.samples);
  for (int c = 0; c < kNumChannels; ++c) {
    EXPECT_LT(a.overall[static_cast<std::size_t>(c)].rms, 1e-6) << kChannelColumns[static_cast<std::size_t>(c)];
    EXPECT_NEAR(a.r2.overall[static_cast<std::size_t>(c)], 1.0, 1e-9);
  }
}

TEST(Compare, NoiseOnlyGivesUnitNormalisedRmsAndNoFindings) {
  const ModelConfig m = paper_wheel_a();
  const std::array<double, kNumChannels> sigma = {0.5, 0.5, 0.03, 5e-4};
  test::Grid g;
  g.loads_N = {40.0, 55.0, 70.0};
  const std::vector<estimator::FitSample> s = test::synthesize(m, g, sigma, 7);
  const ResidualAnalysis a = analyse_residuals(s, evaluate_samples(m, s));
  for (std::size_t c = 0; c < kNumChannels; ++c) {
    EXPECT_NEAR(a.overall[c].rms_normalised, 1.0, 0.25) << kChannelColumns[c];
    EXPECT_NEAR(a.overall[c].rms, sigma[c], 0.25 * sigma[c]);
    EXPECT_TRUE(a.structure[c].findings.empty())
        << a.structure[c].findings.front() << " ratio " << a.structure[c].heteroscedasticity;
  }
}

TEST(Compare, MissingDrivetrainFrictionShowsAsTorqueBias) {
  ModelConfig truth = paper_wheel_a();
  truth.options.enable<DrivetrainFriction>();
  truth.params[effect_param<DrivetrainFriction>(0)] = 0.3;  // T_c [N m]
  const std::array<double, kNumChannels> sigma = {0.5, 0.5, 0.03, 5e-4};
  const std::vector<estimator::FitSample> s = test::synthesize(truth, {}, sigma, 3);
  const ResidualAnalysis a = analyse_residuals(s, evaluate_samples(paper_wheel_a(), s));
  const auto t = static_cast<std::size_t>(Channel::kTorque);
  EXPECT_GT(a.structure[t].bias_z, 10.0);
  EXPECT_NEAR(a.structure[t].bias, 0.3 * (1.0 - 0.0), 0.1);  // mostly T_c sgn(omega) = +T_c
  EXPECT_GT(a.overall[t].rms_normalised, 5.0);
  EXPECT_NEAR(a.overall[0].rms_normalised, 1.0, 0.3);  // drawbar is untouched
  // The JSON names every channel in its unit.
  const nlohmann::json j = analysis_json(a);
  for (const char* c : kChannelColumns) EXPECT_TRUE(j["rms"].contains(c)) << c;
}

TEST(Compare, SinkageBeyondTheRadiusGetsAStatusNotANaN) {
  const ModelConfig m = paper_wheel_a();
  std::vector<estimator::FitSample> s = test::synthesize(m, {}, {0.5, 0.5, 0.03, 5e-4}, 5);
  estimator::FitSample heavy = s.front();
  heavy.load_N = 1e6;  // no sinkage below the radius carries it
  s.push_back(heavy);
  const std::vector<SampleEvaluation> e = evaluate_samples(m, s);
  EXPECT_FALSE(e.back().ok());
  EXPECT_EQ(e.back().status, "cannot_carry_load");
  const ResidualAnalysis a = analyse_residuals(s, e);
  EXPECT_EQ(a.statuses.at("cannot_carry_load"), 1);
  EXPECT_EQ(a.evaluated, a.samples - 1);
  for (const ChannelStats& c : a.overall) EXPECT_TRUE(std::isfinite(c.rms));
}

/// A config's [priors] (here a tight prior on c, far from the truth) reach
/// every fit of diagnose: the baseline's c follows the prior, not the data.
TEST(Diagnose, PriorsReachEveryFit) {
  const ModelConfig m = paper_wheel_a();
  const std::vector<estimator::FitSample> s = test::synthesize(m, {}, {0.4, 0.4, 0.02, 4e-4}, 2);
  DiagnoseSettings st;
  st.folds = 2;
  st.candidates = {"slip_sinkage"};
  const double prior_c_Pa = 3.0 * m.params[Param::kCohesion], prior_std_Pa = 1.0;
  int calls = 0;
  st.prior = [&](const estimator::FreeParameters& free, const Params<double>& start) {
    ++calls;
    estimator::Prior p = estimator::weak_prior(free, start);
    const int i = free.index_of(Param::kCohesion);
    p.mean_si[static_cast<std::size_t>(i)] = prior_c_Pa;
    p.std_si[static_cast<std::size_t>(i)] = prior_std_Pa;
    return p;
  };
  const DiagnoseResult r = diagnose(m, {}, s, st);
  EXPECT_NEAR(r.baseline.model.params[Param::kCohesion], prior_c_Pa, 10.0 * prior_std_Pa);
  EXPECT_GE(calls, 1 + 2 * (1 + st.folds));  // baseline: full + folds; the candidate: starts, full + folds
}

}  // namespace
}  // namespace wtim::lab
