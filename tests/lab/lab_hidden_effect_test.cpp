// Diagnose on synthetic data with a hidden effect: generate measurements from
// a truth that has the effect (distinct soils and wheels, realistic noise),
// diagnose with a baseline that lacks it (and starts from perturbed soil
// values), and check that the recommended effect is the hidden one and that
// after adding it every channel's RMS is within 1.3x the noise sigma.  A
// control without a hidden effect must recommend nothing.
#include <gtest/gtest.h>

#include <functional>

#include "synthetic.h"
#include "wtim/lab/diagnose.h"
#include "wtim/lab/report_json.h"

namespace wtim::lab {
namespace {

ModelConfig paper(const char* file) { return load_model_config(std::string(WTIM_SOURCE_DIR) + "/data/paper/" + file); }

struct Case {
  const char* name;
  const char* config;
  const char* hidden;  ///< nullptr: control
  std::function<void(ModelConfig*)> add;
  std::array<double, kNumChannels> sigma;
  test::Grid grid;
};

/// The baseline the user starts from: the truth without the effect, with
/// soil values 20-30 % off, so that the fit has work to do.
ModelConfig perturbed(ModelConfig m) {
  m.params[Param::kCohesion] *= 1.3;
  m.params[Param::kFrictionAngle] *= 0.85;
  m.params[Param::kShearModulus] *= 1.25;
  return m;
}

void run_case(const Case& k) {
  const ModelConfig baseline = paper(k.config);
  ModelConfig truth = baseline;
  if (k.add) k.add(&truth);
  const std::vector<estimator::FitSample> samples = test::synthesize(truth, k.grid, k.sigma, 42);
  ASSERT_GT(samples.size(), 30u);
  DiagnoseSettings st;
  st.folds = 3;
  const DiagnoseResult r = diagnose(perturbed(baseline), {}, samples, st);
  const nlohmann::json j = diagnose_json(r);
  SCOPED_TRACE(j["verdict"].get<std::string>());
  for (const ModelScore& c : r.candidates) {
    std::cout << "  " << k.name << ": " << c.effect << " cv " << c.cv_score << " bic " << c.bic
              << (c.ok ? "" : " error " + c.error) << "\n";
  }
  std::cout << "  " << k.name << ": baseline cv " << r.baseline.cv_score << " bic " << r.baseline.bic << "\n";
  if (!k.hidden) {
    EXPECT_TRUE(j["recommended"].is_null()) << j["recommended"];
    return;
  }
  ASSERT_FALSE(j["recommended"].is_null());
  EXPECT_EQ(j["recommended"].get<std::string>(), k.hidden);
  for (std::size_t c = 0; c < kNumChannels; ++c) {
    const double after = j["after"]["rms"][kChannelColumns[c]].get<double>();
    EXPECT_LE(after, 1.3 * k.sigma[c]) << kChannelColumns[c] << " baseline "
                                       << j["baseline"]["rms"][kChannelColumns[c]];
  }
}

const std::array<double, kNumChannels> kSigmaA = {0.4, 0.4, 0.02, 4e-4};  // FJS-1, wheel A, ~65 N

TEST(HiddenEffect, SlipSinkage) {
  run_case({"slip_sinkage", "table4_fjs1_wheel_a.toml", "slip_sinkage",
            [](ModelConfig* m) {
              m->options.enable<SlipSinkage>();
              m->params[effect_param<SlipSinkage>(0)] = 0.8;
            },
            kSigmaA, {}});
}

TEST(HiddenEffect, DrivetrainFriction) {
  run_case({"drivetrain_friction", "table6_ugv_clay.toml", "drivetrain_friction",
            [](ModelConfig* m) {
              m->options.enable<DrivetrainFriction>();
              m->params[effect_param<DrivetrainFriction>(0)] = 0.4;
              m->params[effect_param<DrivetrainFriction>(1)] = 0.3;
            },
            {0.5, 0.5, 0.04, 5e-4}, {}});
}

TEST(HiddenEffect, FrontBulldozing) {
  run_case({"front_bulldozing", "table4_fjs1_wheel_a.toml", "front_bulldozing",
            [](ModelConfig* m) {
              m->options.enable<FrontBulldozing>();
              m->params[effect_param<FrontBulldozing>(0)] = 3.0;
            },
            kSigmaA, {}});
}

TEST(HiddenEffect, Sidewalls) {
  test::Grid g;
  g.angles_deg = {0.0, 15.0, 30.0};
  run_case({"sidewalls", "table4_fjs1_wheel_a.toml", "sidewalls", [](ModelConfig* m) { m->options.sidewalls = true; },
            kSigmaA, g});
}

TEST(HiddenEffect, Grousers) {
  run_case({"grousers", "table4_fjs1_wheel_a.toml", "grousers",
            [](ModelConfig* m) {
              m->params[Param::kGrouserHeight] = 0.008;
              m->params[Param::kGrouserAreaRatio] = 0.11;
            },
            kSigmaA, {}});
}

// Issue 15, item 6: the config states the rim of a wheel that has lugs
// (tip radius = rim + h_g); the lugged candidate must explain it to the noise.
TEST(HiddenEffect, GrousersOnTheConfiguredRim) {
  run_case({"grousers_on_rim", "table4_fjs1_wheel_a.toml", "grousers",
            [](ModelConfig* m) {
              m->params[Param::kGrouserHeight] = 0.008;
              m->params[Param::kGrouserAreaRatio] = 0.11;
              m->params[Param::kRadius] += 0.008;
            },
            kSigmaA, {}});
}

TEST(HiddenEffect, WongShear) {
  run_case({"wong_shear", "table4_fjs1_wheel_a.toml", "wong_shear",
            [](ModelConfig* m) {
              m->options.shear = ShearLaw::kWong;
              m->params[Param::kResidualShearRatio] = 0.5;
              m->params[Param::kPeakShearDisplacement] = 0.01;
            },
            kSigmaA, {}});
}

TEST(HiddenEffect, AnisotropicShear) {
  test::Grid g;
  g.angles_deg = {0.0, 15.0, 30.0};
  run_case({"anisotropic_shear", "table4_fjs1_wheel_a.toml", "anisotropic_shear",
            [](ModelConfig* m) {
              m->options.shear_direction = ShearDirection::kAnisotropic;
              m->params[Param::kShearModulusTangential] = 0.02;
              m->params[Param::kShearModulusLateral] = 0.004;
            },
            kSigmaA, g});
}

TEST(HiddenEffect, ControlWithoutHiddenEffectRecommendsNothing) {
  run_case({"control", "table4_fjs1_wheel_a.toml", nullptr, nullptr, kSigmaA, {}});
}

/// Two hidden effects: the first round finds one, the second (from the
/// first's model, with its parameters free) finds the other.
TEST(HiddenEffect, TwoHiddenEffectsTwoRounds) {
  const ModelConfig baseline = paper("table4_fjs1_wheel_a.toml");
  ModelConfig truth = baseline;
  truth.options.enable<SlipSinkage>();
  truth.params[effect_param<SlipSinkage>(0)] = 0.8;
  truth.options.enable<DrivetrainFriction>();
  truth.params[effect_param<DrivetrainFriction>(0)] = 0.3;
  truth.params[effect_param<DrivetrainFriction>(1)] = 0.2;
  const std::vector<estimator::FitSample> samples = test::synthesize(truth, {}, kSigmaA, 11);
  DiagnoseSettings st;
  st.folds = 3;
  const DiagnoseResult r1 = diagnose(perturbed(baseline), {}, samples, st);
  SCOPED_TRACE(r1.verdict);
  ASSERT_GE(r1.recommended, 0);
  const ModelScore& first = r1.candidates[static_cast<std::size_t>(r1.recommended)];
  ASSERT_TRUE(first.effect == "slip_sinkage" || first.effect == "drivetrain_friction") << first.effect;

  DiagnoseSettings st2 = st;
  st2.free_list.clear();
  for (Param p : first.free) st2.free_list += std::string(st2.free_list.empty() ? "" : ",") + param_info(p).path;
  const DiagnoseResult r2 = diagnose(first.model, {}, samples, st2);
  SCOPED_TRACE(r2.verdict);
  ASSERT_GE(r2.recommended, 0);
  const std::string second = r2.candidates[static_cast<std::size_t>(r2.recommended)].effect;
  EXPECT_EQ(second, first.effect == "slip_sinkage" ? "drivetrain_friction" : "slip_sinkage");
  for (std::size_t c = 0; c < kNumChannels; ++c) {
    EXPECT_LE(r2.after_analysis.overall[c].rms, 1.3 * kSigmaA[c]) << kChannelColumns[c];
  }
  std::cout << "  two effects: round 1 " << first.effect << ", round 2 " << second << "\n";
}

}  // namespace
}  // namespace wtim::lab
