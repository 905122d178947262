// Residuals of every sample at a solution, in the channels' own units, for
// RMS reports, robust noise estimates and the chi-square consistency check.
#pragma once

#include <array>
#include <vector>

#include "wtim/estimator/fit_model.h"
#include "wtim/estimator/jacobian_memo.h"
#include "wtim/estimator/noise_model.h"

namespace wtim::estimator {

struct ChannelReport;

struct ResidualTable {
  std::array<std::vector<double>, kNumChannels> raw;         ///< prediction - measurement
  std::array<std::vector<double>, kNumChannels> normalised;  ///< raw / sigma, or whitened (input_noise.h)
  std::array<std::vector<int>, kNumChannels> sample;         ///< the index of each entry's sample
  int failed = 0;                                            ///< samples whose model evaluation failed
  int measurements = 0;                                      ///< measured values over all channels
  double chi2 = 0.0;                                         ///< sum of normalised^2
  double max_equilibrium_error_N = 0.0;

  double chi2_per_dof(int free_count) const {
    const int dof = measurements - free_count;
    return dof > 0 ? chi2 / dof : 0.0;
  }
};

/// The model at (theta, sinkage_m[i]) against each sample.  With `memo`
/// (n pointers, jacobian_memo.h), a sample whose memo is at this point gives
/// its residuals from there instead of a model evaluation.
/// With `whitening` (n entries), the normalised residuals of a sample with
/// active whitening are its whitened ones.
ResidualTable residual_table(const FitModel& m, const double* theta, const FitSample* samples, int n,
                             const double* sinkage_m, JacobianMemo* const* memo = nullptr,
                             const ResidualWhitening* whitening = nullptr);

std::array<ChannelReport, kNumChannels> channel_reports(const ResidualTable& res, const std::vector<FitSample>& samples,
                                                        const std::array<NoiseSource, kNumChannels>& source);

/// Whether chi2 over dof degrees of freedom is inside the central 99.8 % of
/// its distribution (Wilson-Hilferty), i.e. the residuals match the noise.
bool chi2_consistent(double chi2, int dof);
/// Whether chi2 over dof lies above that central 99.8 %: residuals wider than
/// the stated noise allows, which weigh the data less by chi2/dof (the batch,
/// joint and online fits' one rule).
bool chi2_above_noise(double chi2, int dof);

}  // namespace wtim::estimator
