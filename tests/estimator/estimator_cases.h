// Synthetic fits shared by the estimator's tests and their seed sweeps
// (seed_statistics_test.cpp, labelled slow): the paper's wheels A and B on
// one FJS-1 soil for the joint fit, and the calibration bench's FJS-1 cell
// with a slip error correlated in time.
#pragma once

#include <string>

#include "accuracy_case.h"
#include "synthetic_data.h"
#include "wtim/estimator/joint_fit.h"

namespace wtim::test {

/// A start away from FJS-1 (c 800 Pa, phi 37.2 deg, K 2 cm).
inline ModelConfig perturbed(ModelConfig c) {
  c.params[Param::kCohesion] = 1500.0;
  c.params[Param::kFrictionAngle] = 30.0 * kDegToRad;
  c.params[Param::kShearModulus] = 0.01;
  return c;
}

inline SyntheticSpec spec(unsigned seed) {
  SyntheticSpec s;
  s.loads_N = {50.0, 65.0, 80.0};
  s.slips = slip_range(0.05, 0.8, 0.05);
  s.seed = seed;
  return s;
}

inline estimator::FitInput dataset(const ModelConfig& truth, unsigned seed, const std::string& free = "c,phi,K") {
  estimator::FitInput in;
  in.model = perturbed(truth);
  in.free = estimator::FreeParameters::parse(free);
  in.prior = estimator::weak_prior(in.free, in.model.params);
  in.samples = synthetic_run(truth, spec(seed)).samples;
  return in;
}

inline estimator::JointFitInput two_wheels(unsigned seed, const std::string& free = "c,phi,K",
                                          const std::string& shared = "soil.*") {
  estimator::JointFitInput in;
  in.datasets.push_back(dataset(paper_config("table4_fjs1_wheel_a.toml"), seed, free));
  in.datasets.push_back(dataset(paper_config("table4_fjs1_wheel_b.toml"), seed + 1000, free));
  in.shared = estimator::select_free(in.datasets[0].free, shared, "shared");
  return in;
}

/// The README's calibration cell FJS-1, slip sigma 0.02, rho 0.9 per sample
/// (1 s apart), told the correlation time tau_s (0: not told).
inline estimator::FitInput correlated_cell(unsigned seed, double tau_s) {
  const AccuracyCase c = accuracy_cases()[0];  // FJS-1
  const ModelConfig truth = paper_config(c.file);
  SyntheticSpec drive = accuracy_spec(c, seed);
  drive.slip_noise_std = 0.02;
  drive.slip_noise_rho = 0.9;  // per sample; the samples are 1 s apart
  estimator::FitInput in;
  in.model = generic_start(truth, c.shear_param);
  in.free = estimator::FreeParameters::parse(c.free);
  in.prior = estimator::weak_prior(in.free, in.model.params);
  in.samples = synthetic_run(truth, drive).samples;
  in.noise.input.slip_correlation_time_s = tau_s;
  return in;
}

}  // namespace wtim::test
