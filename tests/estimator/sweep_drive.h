// A deterministic drive for the online estimator's benchmarks (the change
// detector's and the calibration's): two wheels, alternately sampled at
// 10 Hz (5 Hz each, the HIL rig's block means), at a soil's lightest and
// heaviest accuracy-case loads, slip a triangle 0.05 -> 0.6 -> 0.05 every
// 20 s, the second wheel half a period behind.  Drawbar pull and torque carry
// Gaussian noise of 5 % and 2 % of their largest value (the accuracy cases');
// the stated sigma is that times `sigma_factor`.  The measured slip is the
// true one plus a white or AR(1) error per wheel, the measured load the true
// one plus white noise; with `state_input_sigma` both sigmas go with the
// sample.  A glitch adds 10-50 sigma to one channel; half of them come in
// pairs (the next sample too).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "accuracy_case.h"
#include "wtim/equilibrium.h"
#include "wtim/estimator/fit_sample.h"
#include "wtim/estimator/online_estimator.h"

namespace wtim::test {

struct DriveNoise {
  double slip_std = 0.0;
  double rho = 0.0;                ///< AR(1) coefficient of the slip error, per wheel sample
  double load_std_fraction = 0.0;  ///< of the wheel's load
  double sigma_factor = 1.0;       ///< stated / true output sigma
  double glitch_rate = 0.0;
  bool state_input_sigma = false;
};

/// A step of the soil at the accuracy bounds (issue 16, item 4): kind 0
/// phi by 1.5 deg, 1 c by max(0.3 kPa, 30 %), 2 the shear modulus by 15 %.
inline ModelConfig stepped_at_accuracy_bound(const AccuracyCase& c, ModelConfig m, int kind) {
  switch (kind) {
    case 0: m.params[Param::kFrictionAngle] += kPhiBound_deg * kDegToRad; break;
    case 1: {
      const double c0 = m.params[Param::kCohesion];
      m.params[Param::kCohesion] += std::max(kCohesionBoundAbs_Pa, kCohesionBoundRel * c0);
      break;
    }
    default: m.params[c.shear_param] *= 1.0 + kShearModulusBoundRel; break;
  }
  return m;
}

class SweepDrive {
 public:
  static constexpr double kDt_s = 0.1;
  static constexpr double kSweepPeriod_s = 20.0, kSlipLow = 0.05, kSlipHigh = 0.6;
  static constexpr double kGlitchPairShare = 0.5;

  SweepDrive(const AccuracyCase& c, const DriveNoise& noise, unsigned seed)
      : noise_(noise), rng_(seed), loads_{c.loads_N.front(), c.loads_N.back()} {}

  /// The soil the wheels run on from now; the output noise is set by the first.
  void set_truth(const ModelConfig& truth) {
    truth_ = truth;
    if (sigma_[0] > 0.0) return;
    double max_dp = 0.0, max_t = 0.0;
    for (double load : loads_) {
      for (double s = kSlipLow; s <= kSlipHigh + 1e-9; s += 0.05) {
        EquilibriumResult eq;
        if (!solve_equilibrium(truth.params, truth.options, load, s, 0.0, {}, &eq).ok()) continue;
        max_dp = std::max(max_dp, std::abs(eq.output.wrench.force_N.x()));
        max_t = std::max(max_t, std::abs(eq.output.torque_Nm()));
      }
    }
    sigma_ = {0.05 * max_dp, 0.02 * max_t};
  }

  /// The next sample, or false when the truth cannot carry the load.
  bool next(estimator::FitSample* out) {
    const int wheel = static_cast<int>(n_ % 2);
    const double t = static_cast<double>(n_) * kDt_s;
    const double phase = std::fmod(t / kSweepPeriod_s + 0.5 * wheel, 1.0);
    const double tri = phase < 0.5 ? 2.0 * phase : 2.0 - 2.0 * phase;
    const double slip_true = kSlipLow + (kSlipHigh - kSlipLow) * tri;
    double& e = slip_error_[static_cast<std::size_t>(wheel)];
    e = noise_.rho * e + std::sqrt(1.0 - noise_.rho * noise_.rho) * noise_.slip_std * gauss_(rng_);
    ++n_;
    const double load_true = loads_[static_cast<std::size_t>(wheel)];
    EquilibriumResult eq;
    if (!solve_equilibrium(truth_.params, truth_.options, load_true, slip_true, 0.0, {}, &eq).ok()) return false;
    estimator::FitSample s;
    s.time_s = t;
    s.wheel = wheel;
    s.slip = std::clamp(slip_true + e, -1.0, 1.0);
    const double load_std = noise_.load_std_fraction * load_true;
    s.load_N = load_true + (load_std > 0.0 ? load_std * gauss_(rng_) : 0.0);
    if (noise_.state_input_sigma) {
      s.input_sigma[static_cast<std::size_t>(estimator::Input::kSlip)] = noise_.slip_std;
      s.input_sigma[static_cast<std::size_t>(estimator::Input::kLoad)] = load_std;
    }
    const std::array<double, 2> value = {eq.output.wrench.force_N.x(), eq.output.torque_Nm()};
    const std::array<int, 2> channel = {static_cast<int>(Channel::kDrawbar), static_cast<int>(Channel::kTorque)};
    const bool glitch = pair_pending_ || unit_(rng_) < noise_.glitch_rate;
    pair_pending_ = glitch && !pair_pending_ && unit_(rng_) < kGlitchPairShare;
    const int glitched = glitch ? static_cast<int>(unit_(rng_) * 2.0) : -1;
    for (std::size_t k = 0; k < 2; ++k) {
      double v = value[k] + sigma_[k] * gauss_(rng_);
      if (static_cast<int>(k) == glitched) v += (unit_(rng_) < 0.5 ? -1.0 : 1.0) * sigma_[k] * (10.0 + 40.0 * unit_(rng_));
      s.set(channel[k], v);
      s.sigma[static_cast<std::size_t>(channel[k])] = noise_.sigma_factor * sigma_[k];
      s.has_sigma[static_cast<std::size_t>(channel[k])] = true;
    }
    *out = s;
    return true;
  }
  double time_s() const { return static_cast<double>(n_) * kDt_s; }

  /// The correlation time [s] of a slip error with AR(1) coefficient `rho`
  /// per wheel sample: each wheel's error steps every 2 kDt_s (the two
  /// wheels alternate), so rho = exp(-2 kDt_s / tau).
  static double correlation_time_s(double rho) { return -2.0 * kDt_s / std::log(rho); }

  /// Feeds `est` this drive's samples until time_s() reaches `until_s`,
  /// solving whenever one is due.
  void drive(estimator::OnlineEstimator* est, double until_s) {
    while (time_s() < until_s) {
      estimator::FitSample s;
      if (!next(&s)) continue;
      est->push(s);
      if (est->solve_due()) est->update();
    }
  }

 private:
  DriveNoise noise_;
  ModelConfig truth_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::array<double, 2> loads_;
  std::array<double, 2> sigma_{};
  std::array<double, 2> slip_error_{};
  bool pair_pending_ = false;
  long n_ = 0;
};

}  // namespace wtim::test
