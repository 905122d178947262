// Which effect is missing: fit the baseline, then for every candidate effect
// not enabled in the config refit with its parameters freed, score each by
// k-fold cross-validated error (held-out design points, normalised by a
// sigma that no model under test chose), with AIC and BIC beside it, rank,
// and recommend one, or none, or say that the data cannot decide
// (model_selection.h: grouped folds, standard errors, ties, plausibility).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/prior.h"
#include "wtim/estimator/soil_library.h"
#include "wtim/lab/catalogue.h"
#include "wtim/lab/model_selection.h"
#include "wtim/lab/residuals.h"

namespace wtim::lab {

struct DiagnoseSettings {
  std::string free_list = estimator::kDefaultFreeList;  ///< the baseline's free parameters
  int folds = 5;                                        ///< k of the k-fold cross-validation
  unsigned seed = 1;                                    ///< fold assignment
  estimator::BatchFitSettings fit;
  /// A candidate must lower the held-out normalised RMS by this fraction...
  double min_cv_improvement = 0.05;
  /// ...and lower BIC by at least this much, to be recommended.
  double min_bic_drop = 10.0;
  std::vector<std::string> candidates;  ///< names to try; empty = every catalogue effect not enabled
  std::vector<std::string> excluded;    ///< names never tried: the config's [hardware] rules them out
  std::function<void(const std::string&)> progress;  ///< called before each fit
  /// Priors of a fit's free parameters at its start (a config's [priors], as
  /// `wtim fit` reads them); empty: estimator::weak_prior.
  std::function<estimator::Prior(const estimator::FreeParameters&, const Params<double>&)> prior;
  /// Per sample, a group label (the CSV's `group` column); empty: by design point.
  std::vector<int> groups;
  /// The soil classes a fitted soil must lie in to be plausible (null: the
  /// parameter table's ranges only), and the [priors] class if one is named.
  const estimator::SoilLibrary* library = nullptr;
  std::string prior_class;
};

/// One model (the baseline or the baseline plus one effect), fitted and scored.
struct ModelScore {
  std::string effect;  ///< "baseline" or the effect's name
  bool ok = false;
  std::string error;   ///< why it could not be scored
  ModelConfig model;   ///< the full-data fit's parameters
  std::vector<Param> free;
  Eigen::MatrixXd covariance_si;  ///< of `free`, from the full-data fit
  std::vector<bool> identifiable;  ///< of each of `free`, by the full-data fit (posterior.h)
  ChannelArray cv_rms{};        ///< held-out RMS per channel [channel unit]
  double cv_score = 0.0;        ///< held-out RMS of r / sigma over all channels
  int cv_failed = 0;            ///< held-out samples the model could not evaluate
  double chi2 = 0.0;            ///< full-data fit, sum of z^2
  int measurements = 0;
  double aic = 0.0, bic = 0.0;  ///< chi2 + 2k, chi2 + k ln(measurements)
  double seconds = 0.0;
  HeldOut held_out;             ///< per design point, for the standard errors
  /// Fitted values outside what is physically plausible: such a model is
  /// never recommended ("acts as a proxy for something else").
  std::vector<Implausibility> implausible;
  bool plausible() const { return implausible.empty(); }
  double cv_score_se = 0.0;              ///< SE of cv_score - the best's (0 for the best)
  double cv_score_se_vs_baseline = 0.0;  ///< SE of cv_score - the baseline's
  bool tied = false;                     ///< within cv_score_se of the best
  int start_index = 0;                   ///< which of the effect's start points (for the folds)
};

/// The verdict for one channel: the plausible candidate that predicts it
/// best held out, against the baseline.
struct ChannelVerdict {
  bool measured = false;
  std::string best;  ///< a candidate's effect, or "baseline"
  double baseline_cv_rms = 0.0, best_cv_rms = 0.0;
  double improvement = 0.0;  ///< 1 - best / baseline, of the held-out normalised RMS
  double se = 0.0;           ///< of that score difference
  std::string words;
};

/// A design point where tied candidates disagree most, in sigmas.
struct DecisivePoint {
  double slip = 0.0, slip_angle_deg = 0.0, load_N = 0.0;
  std::string channel;
  double separation_sigma = 0.0;
};

struct DiagnoseResult {
  int samples = 0;
  ModelScore baseline;
  std::vector<SampleEvaluation> baseline_eval;
  ResidualAnalysis baseline_analysis;
  std::vector<ModelScore> candidates;  ///< ranked: best cv_score first, failed last
  int recommended = -1;                ///< index into candidates, or -1
  std::string verdict;                 ///< the evidence, in plain words
  int groups = 0;                      ///< design points (the units of the folds and the SEs)
  std::vector<std::string> tied;       ///< the best and those within its SE, when it is tied
  std::vector<DecisivePoint> decisive_points;  ///< where the tied ones differ most
  std::array<ChannelVerdict, kNumChannels> by_channel{};
  std::array<ScoringSigmaSource, kNumChannels> sigma_source{};
  std::array<double, kNumChannels> scoring_sigma{};  ///< a channel's pooled or residual sigma (0: per sample)
  std::vector<SampleEvaluation> after_eval;
  /// Each row's prediction sigma from the fit's covariance (prediction_sigma.h; -1: unknown).
  std::vector<ChannelArray> baseline_prediction_sigma, after_prediction_sigma;
  ResidualAnalysis after_analysis;     ///< with the recommended effect (the baseline's when none)
  std::vector<estimator::FitSample> samples_used;  ///< with the sigmas the scores used
};

/// Runs the whole diagnosis.  Throws estimator::FitError when even the
/// baseline cannot be fitted.
DiagnoseResult diagnose(const ModelConfig& model, const estimator::NoiseConfig& noise,
                        std::vector<estimator::FitSample> samples, const DiagnoseSettings& settings);

}  // namespace wtim::lab
