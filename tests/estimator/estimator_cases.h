// Synthetic fits shared by the estimator's tests, their seed sweeps
// (seed_statistics_test.cpp, input_noise_coverage_test.cpp, labelled slow) and
// the calibration bench: the paper's wheels A and B on one FJS-1 soil for the
// joint fit, the accuracy cells from the generic start, FJS-1 with slip
// noise, and the effective-variance fit beside the errors-in-variables one.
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

/// The fit of an accuracy case's run `drive` of `truth` from the generic
/// start, under weak priors (the calibration bench's batch cells).
inline estimator::FitInput accuracy_cell_input(const AccuracyCase& c, const ModelConfig& truth,
                                               const SyntheticSpec& drive) {
  estimator::FitInput in;
  in.model = generic_start(truth, c.shear_param);
  in.free = estimator::FreeParameters::parse(c.free);
  in.prior = estimator::weak_prior(in.free, in.model.params);
  in.samples = synthetic_run(truth, drive).samples;
  return in;
}

/// The mean of an accuracy case's loads [N]: what a load sigma of a given
/// fraction is taken of.
inline double mean_load_N(const AccuracyCase& c) {
  double sum = 0.0;
  for (double l : c.loads_N) sum += l;
  return sum / static_cast<double>(c.loads_N.size());
}

/// The README's calibration cell FJS-1, slip sigma 0.02, rho 0.9 per sample
/// (1 s apart), told the correlation time tau_s (0: not told).
inline estimator::FitInput correlated_cell(unsigned seed, double tau_s) {
  const AccuracyCase c = accuracy_cases()[0];  // FJS-1
  SyntheticSpec drive = accuracy_spec(c, seed);
  drive.slip_noise_std = 0.02;
  drive.slip_noise_rho = 0.9;  // per sample; the samples are 1 s apart
  estimator::FitInput in = accuracy_cell_input(c, paper_config(c.file), drive);
  in.noise.input.slip_correlation_time_s = tau_s;
  return in;
}

/// FJS-1 wheel A's 3 loads x slips 0.05..0.8 in `slip_step`, with a white
/// slip error of `slip_std`, stated with each sample or not.
inline SyntheticSpec fjs1_slip_noise_spec(double slip_std, bool state, unsigned seed, double slip_step = 0.05) {
  SyntheticSpec s;
  s.loads_N = {50.0, 65.0, 80.0};
  s.slips = slip_range(0.05, 0.8, slip_step);
  s.slip_noise_std = slip_std;
  s.state_input_sigma = state;
  s.seed = seed;
  return s;
}

/// The fit of c, phi and K of `truth`'s run `drive`, started at the truth
/// under weak priors.
inline estimator::FitInput at_truth_input(const ModelConfig& truth, const SyntheticSpec& drive) {
  estimator::FitInput in;
  in.model = truth;
  in.free = estimator::FreeParameters::parse("c,phi,K");
  in.prior = estimator::weak_prior(in.free, truth.params);
  in.samples = synthetic_run(truth, drive).samples;
  return in;
}

/// One dataset fitted twice: by the effective variance (the default) and by
/// the exact errors-in-variables reference.
struct EffectiveAndExact {
  estimator::FitResult ev, eiv;
};
inline EffectiveAndExact fit_ev_and_eiv(const estimator::FitInput& in) {
  estimator::BatchFitSettings exact;
  exact.input_noise = estimator::InputNoiseMethod::kErrorsInVariables;
  return {estimator::fit_batch(in), estimator::fit_batch(in, exact)};
}

}  // namespace wtim::test
