// The residual of one sample for Ceres: the model at a latent sinkage h,
// with the load equilibrium F_z(h) = W as a residual of its own, so that the
// equilibrium is exact at the optimum and autodiff sees all of it (no nested
// root-finding inside the cost).
//
//   r_0 = (F_z(theta, h) - W) / sigma_0,  sigma_0 = hypot(equilibrium_rel_sigma * W, sigma_W)
//   r_c = huber((prediction_c(theta, h) - measured_c) / sigma_c)   c = drawbar, lateral, torque, sinkage
//
// A stated load sigma sigma_W (a load cell's) softens r_0: the latent sinkage
// is then that of the true load, F_z(h), and F_z(h) - W is the load error,
// weighed by its sigma.  That is the exact errors-in-variables fit in the
// load, at no extra latent.  (The effective variance, which held the load's
// derivative fixed through a solve, attenuated the load's effect like any
// regression on a noisy regressor: on sand at 3 % load noise c came out
// +0.7 sigma and phi -0.7 sigma on average over 200 seeds.)
//
// With slip or slip-angle noise (input_noise.h) the channel residuals are whitened by
// the sample's own covariance first, r_w = L^-1 (prediction - measured), and
// Huber applies to the whitened components.
//
// The robust loss is applied per channel inside the residual (the square root
// of Huber's rho, signed), not per block: an outlier in torque must not down-
// weight the drawbar pull of the same sample, and the equilibrium residual
// must never be robustified.  Absent channels give 0.
#pragma once

#include <cmath>

#include <ceres/ceres.h>

#include "wtim/estimator/fit_sample.h"
#include "wtim/estimator/free_parameters.h"
#include "wtim/estimator/input_noise.h"
#include "wtim/evaluator.h"
#include "wtim/measurement.h"

namespace wtim::estimator {

struct ResidualSettings {
  /// Equilibrium residual scale as a fraction of W: tight, so that
  /// |F_z - W| ends far below the measurement noise.
  double equilibrium_rel_sigma = 1e-4;
  /// Huber threshold in sigmas; 0 switches the robust loss off.
  double huber_threshold = 3.0;
};

constexpr int kSampleResiduals = 1 + kNumChannels;

/// sigma_0 of the equilibrium residual [N]: the solver's tolerance, and the
/// load's own noise when the sample states one.
inline double equilibrium_sigma_N(const FitSample& s, const ResidualSettings& r) {
  return std::hypot(r.equilibrium_rel_sigma * s.load_N, s.input_sigma[static_cast<std::size_t>(Input::kLoad)]);
}

/// sign(r) sqrt(rho(r^2)) with Huber's rho: r for |r| <= d, else
/// sign(r) sqrt(2 d |r| - d^2).  Continuous with a continuous derivative.
template <typename T>
T huber_residual(const T& r, double threshold) {
  using std::abs;
  using std::sqrt;
  if (!(threshold > 0.0) || std::abs(value_of(r)) <= threshold) return r;
  const T m = sqrt(T(2.0 * threshold) * abs(r) - T(threshold * threshold));
  return value_of(r) < 0.0 ? T(-m) : m;
}

/// The inverse of huber_residual: the normalised residual r whose robust
/// form is m (|r| = (m^2 + d^2) / (2 d) beyond the threshold d).
inline double huber_inverse(double m, double threshold) {
  if (!(threshold > 0.0) || std::abs(m) <= threshold) return m;
  const double r = (m * m + threshold * threshold) / (2.0 * threshold);
  return m < 0.0 ? -r : r;
}

/// omega of the sample's wheel [rad/s]: its own, else the nominal of
/// single_wheel_state (r omega = V driving, (1 + s) V skidding).
template <typename T>
T sample_wheel_speed_rad_s(const FitSample& s, const T& radius_m) {
  if (s.has_omega) return T(s.omega_rad_s);
  const double rim_factor = s.slip >= 0.0 ? 1.0 : 1.0 + s.slip;
  return T(rim_factor * kNominalSpeed_m_s) / radius_m;
}

/// What the sensors of `s` see, after the measurement-model effects
/// (e.g. drivetrain friction on torque), by Channel.
template <typename T>
std::array<T, kNumChannels> predicted_channels(const Params<T>& p, const ModelOptions& opt, const WheelOutput<T>& out,
                                               const FitSample& s) {
  const ChannelPrediction<T> m = predict_channels(p, opt, out, sample_wheel_speed_rad_s(s, p.radius_m()));
  return {m.drawbar_N, m.lateral_N, m.torque_Nm, m.sinkage_m};
}

/// The cost refers to the fixed parameters, options and sample it is given
/// (they must outlive it: the solve's FitModel and sample array do), so that
/// 10^5 samples do not hold 10^5 copies of the 32 parameters (issue 14,
/// item 10: the fit's memory per row).
template <int N>
class SampleCost {
 public:
  /// `whitening`, when given and active, must outlive the cost too.
  SampleCost(const Params<double>& fixed, const ModelOptions& options, const std::array<Param, N>& ids,
             const FitSample& sample, const ResidualSettings& settings, const ResidualWhitening* whitening)
      : fixed_(fixed),
        options_(options),
        ids_(ids),
        sample_(sample),
        settings_(settings),
        whitening_(whitening != nullptr && whitening->active ? whitening : nullptr) {}

  template <typename T>
  bool operator()(const T* theta, const T* sinkage_m, T* residual) const {
    Params<T> p = fixed_.cast<T>();
    for (int i = 0; i < N; ++i) p[ids_[static_cast<std::size_t>(i)]] = theta[i];
    WheelOutput<T> out;
    const Status st = evaluate_at_sinkage(p, options_, sinkage_m[0], T(sample_.slip), T(sample_.slip_angle_rad), &out);
    if (!st.ok()) return false;  // Ceres rejects the step and shrinks the trust region
    residual[0] = (out.wrench.force_N.z() - T(sample_.load_N)) / T(equilibrium_sigma_N(sample_, settings_));
    const std::array<T, kNumChannels> pred = predicted_channels(p, options_, out, sample_);
    if (whitening_ != nullptr) {
      std::array<T, kNumChannels> raw{};
      for (int c = 0; c < kNumChannels; ++c) {
        const auto i = static_cast<std::size_t>(c);
        raw[i] = sample_.has(c) ? T(pred[i] - T(sample_.value[i])) : T(0.0);
      }
      const std::array<T, kNumChannels> w = whiten(*whitening_, raw);
      for (int c = 0; c < kNumChannels; ++c) {
        residual[c + 1] =
            sample_.has(c) ? huber_residual(w[static_cast<std::size_t>(c)], settings_.huber_threshold) : T(0.0);
      }
      return true;
    }
    for (int c = 0; c < kNumChannels; ++c) {
      const auto i = static_cast<std::size_t>(c);
      residual[c + 1] = sample_.has(c) ? huber_residual(T((pred[i] - T(sample_.value[i])) / T(sample_.sigma[i])),
                                                        settings_.huber_threshold)
                                       : T(0.0);
    }
    return true;
  }

 private:
  const Params<double>& fixed_;
  const ModelOptions& options_;
  std::array<Param, N> ids_;
  const FitSample& sample_;
  ResidualSettings settings_;
  const ResidualWhitening* whitening_;
};

/// The autodiff cost of one sample for `free.size()` parameters
/// (1..kMaxFreeParams).  `fixed`, `options`, `sample` and `whitening` (may be
/// null: no input noise) must outlive it.
ceres::CostFunction* make_sample_cost(const Params<double>& fixed, const ModelOptions& options,
                                      const FreeParameters& free, const FitSample& sample,
                                      const ResidualSettings& settings, const ResidualWhitening* whitening = nullptr);

}  // namespace wtim::estimator
