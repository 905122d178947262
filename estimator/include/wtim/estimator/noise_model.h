// Where each channel's noise sigma comes from, in this order: the sample's
// own *_std column, the config's [noise] table, or a robust estimate from the
// fit's residuals (1.4826 * median |residual|).  The report says which.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "wtim/config/config_reader.h"
#include "wtim/estimator/fit_sample.h"

namespace wtim::estimator {

enum class NoiseSource { kAbsent, kPerSample, kConfig, kRobustEstimate };
const char* noise_source_name(NoiseSource s);  ///< "per_sample", "config", "robust_residual", "absent"

/// The inputs' noise in [noise] (the CSV's column names), for rows that do
/// not state their own; 0 = exact.
struct InputNoiseConfig {
  double slip_std = 0.0;
  double omega_std_rad_s = 0.0;
  double ground_speed_std_m_s = 0.0;
  double load_std_N = 0.0;
  double slip_angle_std_rad = 0.0;  ///< the key is slip_angle_std_deg
  /// The slip error's correlation time between samples of one wheel
  /// (slip_correlation.h); 0: independent.  Needs time_s in every row.
  double slip_correlation_time_s = 0.0;
  bool any() const {
    return slip_std > 0.0 || omega_std_rad_s > 0.0 || ground_speed_std_m_s > 0.0 || load_std_N > 0.0 ||
           slip_angle_std_rad > 0.0;
  }
};

/// The [noise] table: drawbar_std_N, lateral_std_N, torque_std_Nm,
/// sinkage_std_m; 0 = not given.  And the inputs' (InputNoiseConfig).
struct NoiseConfig {
  std::array<double, kNumChannels> std{};
  InputNoiseConfig input;
};

/// Reads [noise] (marking its keys used).  Throws ConfigError for sigma <= 0.
NoiseConfig read_noise_config(const ConfigReader& reader);

/// The sample of a CSV row with its input noise resolved, each input from
/// the row's own column, else from `noise.input`: slip from slip_std, else
/// from the speeds' sigmas through eq 20 at the row's omega_rad_s and
/// ground_speed_m_s with the wheel radius.  Throws std::invalid_argument
/// naming the line and the column when a speed sigma is stated for a row
/// without both speeds (its slip noise cannot be derived).
FitSample to_fit_sample(const Measurement& m, const NoiseConfig& noise, double radius_m);

/// Gives every present channel of every sample a sigma: its own, else the
/// config's, else `provisional` (to be replaced by a robust estimate).
/// Returns the source of each channel (for the samples lacking their own).
std::array<NoiseSource, kNumChannels> resolve_noise(const NoiseConfig& config,
                                                    const std::array<double, kNumChannels>& provisional,
                                                    std::vector<FitSample>* samples);

/// A scale for a channel with no stated sigma: 5 % of the RMS of its
/// measured values, floored, so that a first fit weights channels sensibly.
std::array<double, kNumChannels> provisional_sigmas(const std::vector<FitSample>& samples);

/// A normal distribution's sigma per median absolute deviation.
constexpr double kMadToSigma = 1.4826;

/// 1.4826 * median |r|, the Gaussian-consistent MAD; 0 for no residuals.
double robust_sigma(std::vector<double> residuals);

/// Sets sigma[c] of every sample without its own sigma on channel c to sigma_c.
void assign_sigma(int channel, double sigma, std::vector<FitSample>* samples);

}  // namespace wtim::estimator
