// A deterministic "drive": the synthetic samples of a run in a seeded random
// order, with increasing time stamps, as the online estimator would see them.
#pragma once

#include <algorithm>
#include <random>

#include "synthetic_data.h"
#include "wtim/estimator/online_estimator.h"

namespace wtim::test {

inline std::vector<estimator::FitSample> shuffled_stream(const ModelConfig& truth, SyntheticSpec spec, int repeats,
                                                         double t0_s, double dt_s) {
  std::vector<estimator::FitSample> out;
  for (int k = 0; k < repeats; ++k) {
    spec.seed = spec.seed * 7919u + static_cast<unsigned>(k);
    std::vector<estimator::FitSample> run = synthetic_run(truth, spec).samples;
    std::mt19937_64 rng(spec.seed);
    std::shuffle(run.begin(), run.end(), rng);
    out.insert(out.end(), run.begin(), run.end());
  }
  for (std::size_t i = 0; i < out.size(); ++i) out[i].time_s = t0_s + dt_s * static_cast<double>(i);
  return out;
}

/// Online settings whose budget is bounded by iterations only (no clock).
inline estimator::OnlineSettings iteration_bounded_settings() {
  estimator::OnlineSettings s;
  s.window_capacity = 200;
  s.min_samples = 20;
  s.solve_every_samples = 10;
  s.budget.max_iterations = 1;
  s.budget.max_solver_time_s = 1e6;
  s.acquisition_budget.max_iterations = 20;
  s.acquisition_budget.max_solver_time_s = 1e6;
  return s;
}

inline ModelConfig fjs1_start() {
  ModelConfig c = paper_config("table4_fjs1_wheel_a.toml");
  c.params[Param::kCohesion] = 1500.0;
  c.params[Param::kFrictionAngle] = 30.0 * kDegToRad;
  c.params[Param::kShearModulus] = 0.01;
  return c;
}

}  // namespace wtim::test
