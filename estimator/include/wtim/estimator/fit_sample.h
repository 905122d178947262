// One measurement as the estimator stores it: fixed-size, no optionals, so
// that a window of them is one preallocated array.  A channel is present
// when its bit is set; its sigma is then resolved (> 0).
#pragma once

#include <array>
#include <cstdint>

#include "wtim/io/measurement_csv.h"

namespace wtim::estimator {

/// A sample's inputs that are measured, not exact (issue 16): their noise
/// enters the residuals through the model's total derivative (input_noise.h).
enum class Input { kSlip = 0, kSlipAngle = 1, kLoad = 2 };
constexpr int kNumInputs = 3;

struct FitSample {
  double time_s = 0.0;
  double slip = 0.0;                           ///< eq 20, in [-1, 1]
  double slip_angle_rad = 0.0;                 ///< beta
  double load_N = 0.0;                         ///< W, > 0
  std::array<double, kNumChannels> value{};    ///< measured, by Channel
  std::array<double, kNumChannels> sigma{};    ///< noise std of each present channel
  std::array<bool, kNumChannels> has_sigma{};  ///< sigma came with the sample
  std::uint8_t present = 0;                    ///< bit c set: channel c measured
  /// omega of the wheel [rad/s] from the row's omega_rad_s; when absent
  /// (has_omega false) the single-wheel nominal of single_wheel_state is used.
  double omega_rad_s = 0.0;
  bool has_omega = false;
  /// The wheel of a multi-wheel log: a slip error is shared only between
  /// samples of one wheel (slip_correlation.h).
  int wheel = 0;
  /// Noise std of slip, slip angle [rad] and load [N], by Input; 0 = exact.
  std::array<double, kNumInputs> input_sigma{};

  bool has_input_noise() const { return input_sigma[0] > 0.0 || input_sigma[1] > 0.0 || input_sigma[2] > 0.0; }
  bool has(Channel c) const { return (present >> static_cast<int>(c)) & 1u; }
  bool has(int c) const { return (present >> c) & 1u; }
  void set(int c, double v) {
    value[static_cast<std::size_t>(c)] = v;
    present = static_cast<std::uint8_t>(present | (1u << c));
  }
  int channel_count() const {
    int n = 0;
    for (int c = 0; c < kNumChannels; ++c) n += has(c) ? 1 : 0;
    return n;
  }
};

/// Copies the channels and per-sample sigmas of a CSV row; sigmas that the
/// row lacks stay 0 until a NoiseModel resolves them.
FitSample to_fit_sample(const Measurement& m);

}  // namespace wtim::estimator
