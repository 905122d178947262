// What every batch fit does to its samples before the first solve (private
// to estimator/src): the checks on what can be fitted, the samples with a
// measured channel, the noise sigmas, the sinkages seated at the start, and
// the samples the model cannot evaluate there left out with their reasons.
// fit_batch (batch_fit.cpp) and fit_joint (joint_fit.cpp) share it, so that
// a dataset in a joint fit is read and rejected exactly as on its own.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/residual_stats.h"

namespace wtim::estimator::detail {

struct PreparedSamples {
  std::vector<FitSample> samples;  ///< with a channel, evaluable, sigmas resolved
  std::vector<int> index;          ///< of each into the given samples
  std::vector<double> sinkage_m;   ///< seated at the start
  std::array<NoiseSource, kNumChannels> source{};
  std::vector<RejectedSample> rejected;  ///< the model cannot evaluate them at the start
  int without_channels = 0;              ///< given samples with no measured channel
  int size() const { return static_cast<int>(samples.size()); }
};

/// Throws FitError for samples that cannot be fitted (too many, too few, no
/// channel), also when too few are left after the rejections.
PreparedSamples prepare_samples(std::vector<FitSample> given, const NoiseConfig& noise, const FitModel& model,
                                const double* theta, const BatchFitSettings& settings);

/// Replaces each robust-estimated sigma by 1.4826 MAD of its residuals;
/// true when one changed.
bool update_robust_sigmas(const std::array<NoiseSource, kNumChannels>& source, const ResidualTable& res,
                          std::vector<FitSample>* samples);

/// Whether the solve is a result (see FitResult::failed): the reason, or
/// "".  NO_CONVERGENCE is left to the caller's test of its gradient.
std::string solve_failure(const SolveOutcome& o);

/// The settings' progress, throttled to one line per progress_period_s, as
/// an observer of a solve's iterations; empty without progress.
IterationObserver iteration_progress(const BatchFitSettings& settings, int pass);

/// The settings' progress line, when set.
void say(const BatchFitSettings& settings, const std::string& what);

}  // namespace wtim::estimator::detail
