// Honest model selection for the lab (issue 15, items 4-5): cross-validation
// grouped by design point, a standard error for every held-out score from
// the paired per-group differences, ties reported as ties, and fitted
// parameters checked against what is physically plausible.  diagnose.cpp
// scores the models; this file decides what the scores can say.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "wtim/config/model_config.h"
#include "wtim/estimator/fit_sample.h"
#include "wtim/estimator/soil_library.h"

namespace wtim::lab {

/// Design-point groups of the samples: `labels[i]` when given (a CSV
/// `group` column), else slip rounded to 0.01 and slip angle to 0.1 deg (the
/// load is measured, not set, and repeats of one point are one group).
std::vector<int> design_groups(const std::vector<estimator::FitSample>& samples, const std::vector<int>& labels = {});

/// Folds that keep each group whole: the groups shuffled with `seed`, then
/// dealt round-robin.  fold[i] of sample i.
std::vector<int> group_folds(const std::vector<int>& groups, int folds, unsigned seed);

/// Held-out sums of one model, per group: sum of z^2 over all channels, and
/// per channel, with their counts.
struct HeldOut {
  std::vector<double> sq_z;  ///< by group
  std::vector<int> n;
  std::array<std::vector<double>, kNumChannels> sq_z_channel;
  std::array<std::vector<int>, kNumChannels> n_channel;
  void resize(int groups);
};

/// The standard error of score(a) - score(b), score = sqrt(mean z^2), from
/// the paired per-group differences of the sums (groups as the units),
/// through d sqrt(x) = dx / (2 sqrt(x)).  `channel` < 0: all channels.
double paired_score_se(const HeldOut& a, const HeldOut& b, int channel = -1);
/// RMS of z over the held-out samples (all channels, or one).
double held_out_score(const HeldOut& h, int channel = -1);

/// Where a scoring sigma came from, per channel.
enum class ScoringSigmaSource { kStated, kRepeatScatter, kBestCandidateResiduals, kNone };
const char* scoring_sigma_source_name(ScoringSigmaSource s);

/// The scatter of repeats within design points, pooled per channel: its sigma
/// and degrees of freedom (0 when no group has two samples).
struct RepeatScatter {
  std::array<double, kNumChannels> sigma{};
  std::array<int, kNumChannels> dof{};
};
RepeatScatter repeat_scatter(const std::vector<estimator::FitSample>& samples, const std::vector<int>& groups);
/// A pooled scatter is used only with at least this many degrees of freedom:
/// its sigma is then known to about 1 / sqrt(2 dof) = 16 %.
constexpr int kMinRepeatDof = 20;

/// A fitted value outside what is physically plausible.
struct Implausibility {
  std::string param;  ///< dotted path, or "soil" for the joint class test
  double value = 0.0;  ///< config units (0 for "soil")
  std::string range;   ///< what it should lie in, in words
};

/// The free parameters of a fit against the parameter table's plausible
/// ranges and fit bounds, and the fitted soil jointly inside one class's box
/// of `library` (each value +- 2 sigma of the class), or of `prior_class`
/// when the config names one.  A value at its bound acts as a proxy when the
/// data pin it there: when it is identifiable (`identifiable`, by free index;
/// null: every one is).  One the data leave open says nothing at its bound:
/// hidden lugs fitted with their area ratio at 0, which the data did not
/// resolve, were called implausible and lost to a stand-in
/// (bench_lab_decisions, with per-trial offsets: `rut` in 8 of 8 runs).
std::vector<Implausibility> implausibilities(const ModelConfig& fitted, const std::vector<Param>& free,
                                              const estimator::SoilLibrary* library, const std::string& prior_class,
                                              const std::vector<bool>* identifiable = nullptr);

}  // namespace wtim::lab
