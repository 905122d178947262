// The lab's hidden-effect cases, shared by the slow tests
// (lab_hidden_effect_test.cpp: one seed each) and the decision-rule
// benchmark (bench/lab_decision_bench.cpp: many seeds, half amplitudes,
// misstated noise and per-trial offsets, issue 15, item 8).  Each case is a
// truth with one catalogue effect at an amplitude (1 = the tests' value), the
// noise it is measured with, and the grid of operating points.
#pragma once

#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "synthetic.h"
#include "wtim/effects/registry.h"

namespace wtim::lab::test {

inline ModelConfig paper(const std::string& file) {
  return load_model_config(std::string(WTIM_SOURCE_DIR) + "/data/paper/" + file);
}

/// The baseline the user starts from: the truth without the effect, with
/// soil values 20-30 % off, so that the fit has work to do.
inline ModelConfig perturbed(ModelConfig m) {
  m.params[Param::kCohesion] *= 1.3;
  m.params[Param::kFrictionAngle] *= 0.85;
  m.params[Param::kShearModulus] *= 1.25;
  return m;
}

constexpr std::array<double, kNumChannels> kSigmaA = {0.4, 0.4, 0.02, 4e-4};  // FJS-1, wheel A, ~65 N

struct HiddenCase {
  std::string name;
  std::string config;
  std::string hidden;  ///< the effect expected; empty: the control
  /// Adds the effect at `amplitude` times the tests' strength (1: as the
  /// tests have it; 0.5: half the departure from the effect-free model).
  std::function<void(ModelConfig*, double amplitude)> add;
  std::array<double, kNumChannels> sigma = kSigmaA;
  Grid grid;
  bool scalable = true;  ///< false: an on/off effect (side walls), no half amplitude
};

inline Grid with_angles() {
  Grid g;
  g.angles_deg = {0.0, 15.0, 30.0};
  return g;
}

/// Every catalogue effect as a hidden case (lab/src/catalogue.cpp's names).
inline HiddenCase hidden_case(std::string name, std::string config, std::string hidden,
                              std::function<void(ModelConfig*, double)> add,
                              const std::array<double, kNumChannels>& sigma = kSigmaA, Grid grid = Grid{},
                              bool scalable = true) {
  return {std::move(name), std::move(config), std::move(hidden), std::move(add), sigma, std::move(grid), scalable};
}

inline std::vector<HiddenCase> hidden_effect_cases() {
  const std::string fjs1 = "table4_fjs1_wheel_a.toml";
  std::vector<HiddenCase> c;
  c.push_back(hidden_case("slip_sinkage", fjs1, "slip_sinkage",
               [](ModelConfig* m, double a) {
                 m->options.enable<SlipSinkage>();
                 m->params[effect_param<SlipSinkage>(0)] = 0.8 * a;
               }));
  c.push_back(hidden_case("drivetrain_friction", "table6_ugv_clay.toml", "drivetrain_friction",
               [](ModelConfig* m, double a) {
                 m->options.enable<DrivetrainFriction>();
                 m->params[effect_param<DrivetrainFriction>(0)] = 0.4 * a;
                 m->params[effect_param<DrivetrainFriction>(1)] = 0.3 * a;
               },
               {0.5, 0.5, 0.04, 5e-4}));
  c.push_back(hidden_case("front_bulldozing", fjs1, "front_bulldozing", [](ModelConfig* m, double a) {
                 m->options.enable<FrontBulldozing>();
                 m->params[effect_param<FrontBulldozing>(0)] = 3.0 * a;
               }));
  c.push_back(hidden_case("sidewalls", fjs1, "sidewalls", [](ModelConfig* m, double) { m->options.sidewalls = true; }, kSigmaA,
               with_angles(), false));
  c.push_back(hidden_case("grousers", fjs1, "grousers", [](ModelConfig* m, double a) {
                 m->params[Param::kGrouserHeight] = 0.008 * a;
                 m->params[Param::kGrouserAreaRatio] = 0.11;
               }));
  // Issue 15, item 6: the config states the rim of a wheel that has lugs.
  c.push_back(hidden_case("grousers_on_rim", fjs1, "grousers", [](ModelConfig* m, double a) {
                 m->params[Param::kGrouserHeight] = 0.008 * a;
                 m->params[Param::kGrouserAreaRatio] = 0.11;
                 m->params[Param::kRadius] += 0.008 * a;
               }));
  c.push_back(hidden_case("wong_shear", fjs1, "wong_shear", [](ModelConfig* m, double a) {
                 m->options.shear = ShearLaw::kWong;
                 m->params[Param::kResidualShearRatio] = 1.0 - 0.5 * a;  // 1: no hump
                 m->params[Param::kPeakShearDisplacement] = 0.01;
               }));
  c.push_back(hidden_case("anisotropic_shear", fjs1, "anisotropic_shear",
               [](ModelConfig* m, double a) {
                 m->options.shear_direction = ShearDirection::kAnisotropic;
                 m->params[Param::kShearModulusTangential] = 0.02;
                 m->params[Param::kShearModulusLateral] = 0.02 - 0.016 * a;  // equal: isotropic
               },
               kSigmaA, with_angles()));
  // The three effect modules the slow tests do not hide, at amplitudes of
  // their own tests (tests/lab/trench_bulldozing_test.cpp, effect_hooks_test.cpp).
  c.push_back(hidden_case("trench_bulldozing", fjs1, "trench_bulldozing",
               [](ModelConfig* m, double a) {
                 m->options.enable<TrenchBulldozing>();
                 m->params[effect_param<TrenchBulldozing>(0)] = 1.0 * a;
               },
               kSigmaA, with_angles()));
  c.push_back(hidden_case("rim_friction", fjs1, "rim_friction", [](ModelConfig* m, double a) {
                 m->options.enable<RimFriction>();
                 m->params[effect_param<RimFriction>(0)] = 20.0 * kDegToRad * a;
               }));
  c.push_back(hidden_case("rut", fjs1, "rut", [](ModelConfig* m, double a) {
                 m->options.enable<Rut>();
                 m->params[effect_param<Rut>(0)] = 0.005 * a;
               }));
  return c;
}

/// `trials` repeats of the grid, each with its own noise and a per-trial
/// offset per channel of N(0, offset_fraction sigma) shared by all its rows
/// (a sandbox prepared anew); the samples state `stated_factor[c]` x the
/// true sigma.
inline std::vector<estimator::FitSample> synthesize_trials(const ModelConfig& truth, const Grid& grid,
                                                           const std::array<double, kNumChannels>& sigma, int trials,
                                                           double offset_fraction,
                                                           const std::array<double, kNumChannels>& stated_factor,
                                                           unsigned seed) {
  std::mt19937_64 rng(seed * 7919u + 13u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<estimator::FitSample> out;
  for (int t = 0; t < trials; ++t) {
    std::array<double, kNumChannels> offset{};
    for (int c = 0; c < kNumChannels; ++c) {
      offset[static_cast<std::size_t>(c)] = offset_fraction * sigma[static_cast<std::size_t>(c)] * gauss(rng);
    }
    for (estimator::FitSample s : synthesize(truth, grid, sigma, seed * 101u + static_cast<unsigned>(t))) {
      for (int c = 0; c < kNumChannels; ++c) {
        const auto k = static_cast<std::size_t>(c);
        if (!s.has(c)) continue;
        s.value[k] += offset[k];
        s.sigma[k] = stated_factor[k] * sigma[k];
      }
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace wtim::lab::test
