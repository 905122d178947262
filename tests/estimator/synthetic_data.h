// Synthetic measurements from the model itself: the equilibrium at each load
// x slip, with seeded Gaussian noise on drawbar pull and torque.  The noise
// sigmas are stated as fractions of the largest |value| of the run, like the
// issue's "2 % torque, 5 % drawbar pull".
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "paper_cases.h"
#include "wtim/estimator/fit_sample.h"

namespace wtim::test {

struct SyntheticSpec {
  std::vector<double> loads_N;
  std::vector<double> slips;
  double slip_angle_rad = 0.0;
  double drawbar_noise_fraction = 0.05;
  double torque_noise_fraction = 0.02;
  bool state_sigma = true;  ///< write the sigma into each sample
  /// Input noise (issue 16): the recorded slip and load miss the true ones by
  /// seeded Gaussian errors; slip's is AR(1) over the run's order with rho.
  double slip_noise_std = 0.0;
  double slip_noise_rho = 0.0;
  double load_noise_std_N = 0.0;
  bool state_input_sigma = true;  ///< write the input sigmas into each sample
  unsigned seed = 1;
};

inline std::vector<double> slip_range(double from, double to, double step) {
  std::vector<double> s;
  for (double x = from; x <= to + 1e-9; x += step) s.push_back(x);
  return s;
}

struct SyntheticRun {
  std::vector<estimator::FitSample> samples;
  double drawbar_sigma_N = 0.0;
  double torque_sigma_Nm = 0.0;
};

inline SyntheticRun synthetic_run(const ModelConfig& truth, const SyntheticSpec& spec) {
  SyntheticRun run;
  std::vector<WheelOutput<double>> outs;
  std::vector<std::pair<double, double>> points;
  double max_dp = 0.0, max_t = 0.0;
  for (double load : spec.loads_N) {
    for (double slip : spec.slips) {
      EquilibriumResult eq;
      if (!solve_equilibrium(truth.params, truth.options, load, slip, spec.slip_angle_rad, {}, &eq).ok()) continue;
      outs.push_back(eq.output);
      points.emplace_back(load, slip);
      max_dp = std::max(max_dp, std::abs(eq.output.wrench.force_N.x()));
      max_t = std::max(max_t, std::abs(eq.output.torque_Nm()));
    }
  }
  run.drawbar_sigma_N = spec.drawbar_noise_fraction * max_dp;
  run.torque_sigma_Nm = spec.torque_noise_fraction * max_t;
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  // Independent streams, so that adding input noise keeps the output noise
  // (a distribution of its own too: normal_distribution caches a value).
  std::mt19937_64 input_rng(spec.seed ^ 0x9e3779b97f4a7c15ull);
  std::normal_distribution<double> input_gauss(0.0, 1.0);
  double slip_error = 0.0;
  for (std::size_t i = 0; i < outs.size(); ++i) {
    estimator::FitSample s;
    s.time_s = static_cast<double>(i);
    const double innovation = std::sqrt(1.0 - spec.slip_noise_rho * spec.slip_noise_rho) * input_gauss(input_rng);
    slip_error = i == 0 ? input_gauss(input_rng) : spec.slip_noise_rho * slip_error + innovation;
    s.load_N = points[i].first + spec.load_noise_std_N * input_gauss(input_rng);
    s.slip = std::clamp(points[i].second + spec.slip_noise_std * slip_error, -1.0, 1.0);
    if (spec.state_input_sigma) {
      s.input_sigma[static_cast<std::size_t>(estimator::Input::kSlip)] = spec.slip_noise_std;
      s.input_sigma[static_cast<std::size_t>(estimator::Input::kLoad)] = spec.load_noise_std_N;
    }
    s.slip_angle_rad = spec.slip_angle_rad;
    s.set(static_cast<int>(Channel::kDrawbar), outs[i].wrench.force_N.x() + run.drawbar_sigma_N * gauss(rng));
    s.set(static_cast<int>(Channel::kTorque), outs[i].torque_Nm() + run.torque_sigma_Nm * gauss(rng));
    if (spec.state_sigma) {
      s.sigma[static_cast<std::size_t>(Channel::kDrawbar)] = run.drawbar_sigma_N;
      s.sigma[static_cast<std::size_t>(Channel::kTorque)] = run.torque_sigma_Nm;
      s.has_sigma[static_cast<std::size_t>(Channel::kDrawbar)] = true;
      s.has_sigma[static_cast<std::size_t>(Channel::kTorque)] = true;
    }
    run.samples.push_back(s);
  }
  return run;
}

/// The accuracy goal, from the one parameter table (params.h): phi within
/// 1.5 deg, K within 15 %, c within the larger of 0.3 kPa and 30 %.
constexpr double kPhiBound_deg = param_info(Param::kFrictionAngle).accuracy.absolute_si * kRadToDeg;
constexpr double kShearModulusBoundRel = param_info(Param::kShearModulus).accuracy.relative;
constexpr double kCohesionBoundAbs_Pa = param_info(Param::kCohesion).accuracy.absolute_si;
constexpr double kCohesionBoundRel = param_info(Param::kCohesion).accuracy.relative;

inline bool cohesion_within(double estimate_Pa, double truth_Pa) {
  return std::abs(estimate_Pa - truth_Pa) <= std::max(kCohesionBoundAbs_Pa, kCohesionBoundRel * truth_Pa);
}

}  // namespace wtim::test
