// Diagnose on synthetic data with a hidden effect: generate measurements from
// a truth that has the effect (distinct soils and wheels, realistic noise),
// diagnose with a baseline that lacks it (and starts from perturbed soil
// values), and check that the recommended effect is the hidden one and that
// after adding it every channel's RMS is within 1.3x the noise sigma.  A
// control without a hidden effect must recommend nothing.
#include <gtest/gtest.h>

#include <functional>

#include "hidden_effect_cases.h"
#include "wtim/lab/diagnose.h"
#include "wtim/lab/report_json.h"

namespace wtim::lab {
namespace {

using test::kSigmaA;
using test::paper;
using test::perturbed;

void run_case(const test::HiddenCase& k, bool control = false) {
  const ModelConfig baseline = paper(k.config);
  ModelConfig truth = baseline;
  if (!control) k.add(&truth, 1.0);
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
  if (control) {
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

/// The shared case of that name (hidden_effect_cases.h).
test::HiddenCase named(const std::string& name) {
  for (const test::HiddenCase& c : test::hidden_effect_cases()) {
    if (c.name == name) return c;
  }
  throw std::runtime_error("no hidden-effect case " + name);
}

TEST(HiddenEffect, SlipSinkage) { run_case(named("slip_sinkage")); }
TEST(HiddenEffect, DrivetrainFriction) { run_case(named("drivetrain_friction")); }
TEST(HiddenEffect, FrontBulldozing) { run_case(named("front_bulldozing")); }
TEST(HiddenEffect, Sidewalls) { run_case(named("sidewalls")); }
TEST(HiddenEffect, Grousers) { run_case(named("grousers")); }
// Issue 15, item 6: the config states the rim of a wheel that has lugs
// (tip radius = rim + h_g); the lugged candidate must explain it to the noise.
TEST(HiddenEffect, GrousersOnTheConfiguredRim) { run_case(named("grousers_on_rim")); }
TEST(HiddenEffect, WongShear) { run_case(named("wong_shear")); }
TEST(HiddenEffect, AnisotropicShear) { run_case(named("anisotropic_shear")); }
TEST(HiddenEffect, ControlWithoutHiddenEffectRecommendsNothing) { run_case(named("slip_sinkage"), true); }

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
