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

/// The [noise] table: drawbar_std_N, lateral_std_N, torque_std_Nm,
/// sinkage_std_m; 0 = not given.
struct NoiseConfig {
  std::array<double, kNumChannels> std{};
};

/// Reads [noise] (marking its keys used).  Throws ConfigError for sigma <= 0.
NoiseConfig read_noise_config(const ConfigReader& reader);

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
