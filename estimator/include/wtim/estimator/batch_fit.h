// The batch fit behind `wtim fit`: all samples at once, with the noise sigma
// resolved per channel, the weak priors, and the posterior analysis.
#pragma once

#include <functional>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "wtim/config/model_config.h"
#include "wtim/estimator/fit_model.h"
#include "wtim/estimator/noise_model.h"
#include "wtim/estimator/posterior.h"
#include "wtim/estimator/window_solver.h"

namespace wtim::estimator {

/// Bad input to a fit (too few samples, every channel missing, ...); the
/// message says what is missing.
class FitError : public std::runtime_error {
 public:
  explicit FitError(const std::string& what) : std::runtime_error(what) {}
};

/// How input noise enters the fit (input_noise.h, errors_in_variables.h).
enum class InputNoiseMethod {
  kEffectiveVariance,  ///< whitening by the total derivative, first order (default)
  kErrorsInVariables,  ///< latent inputs per sample, exact; from the first's solution
};

struct BatchFitSettings {
  /// A fit that runs out of it is a result only when it ended near the
  /// optimum (FitResult::failed).  200 left the lab's baseline fits of data
  /// with a hidden effect still crawling along their ridge, 1-18 posterior
  /// sigmas from the optimum; they converge within 400.  A fit that converges
  /// sooner is not slowed.
  SolverBudget budget{1000, 1e6};
  ResidualSettings residual;
  AccuracyTargets accuracy = AccuracyTargets::from_parameter_table();  ///< identifiable; [accuracy], [fit] identifiable_ratio
  int robust_noise_passes = 2;  ///< re-solves after re-estimating a robust sigma
  /// Re-solves after re-evaluating the input-noise whitening at the
  /// solution (input_noise.h): its G is taken at the start for the first solve.
  int input_noise_passes = 2;
  InputNoiseMethod input_noise = InputNoiseMethod::kEffectiveVariance;  ///< [fit] input_noise
  /// The sandwich (HAC) covariance over the rows in their order (sandwich.h),
  /// used where it exceeds the model-based one ([fit] sandwich).
  bool sandwich = true;
  /// Before the full solve, short solves on a subsample from the start and
  /// from a grid of (c, phi) starts pick the basin: cohesion and friction
  /// trade off, and from a poor start the fit can stall at the c = 0 bound.
  bool multi_start = true;
  int multi_start_samples = 60;  ///< subsample size of the short solves
  int multi_start_iterations = 30;
  /// More samples than this are refused before any work ([fit] max_rows):
  /// 10^6 rows once ran past 120 s at 2.1 GB with no word.
  int max_rows = 100000;
  /// Called with a line of progress, at most every progress_period_s during
  /// a solve and once per phase, when set (`wtim fit` prints it on stderr).
  std::function<void(const std::string&)> progress;
  double progress_period_s = 2.0;
};

struct FitInput {
  ModelConfig model;  ///< fixed parameters, and the start values of the free ones
  FreeParameters free;
  Prior prior;  ///< indexed like `free`
  NoiseConfig noise;
  std::vector<FitSample> samples;
};

struct ChannelReport {
  int count = 0;                ///< samples that measured the channel
  double rms = 0.0;             ///< RMS residual in the channel's unit
  double rms_normalised = 0.0;  ///< RMS of residual / sigma (1 = consistent)
  double sigma = 0.0;           ///< the sigma used (median over samples)
  NoiseSource source = NoiseSource::kAbsent;
};

/// A sample the model cannot evaluate at the fit's start, left out with the
/// reason (one such row used to make the whole cost fail at iteration 0).
struct RejectedSample {
  int index = 0;  ///< into FitInput::samples
  std::string reason;
};

struct FitResult {
  /// The solve failed (Ceres FAILURE), ran out of its budget without
  /// converging (NO_CONVERGENCE), or never left its start: the parameters
  /// are not a result, whatever they read.  `failure` says which.
  bool failed = false;
  std::string failure;
  std::vector<RejectedSample> rejected_samples;
  FreeParameters free;
  Params<double> params;  ///< every parameter, SI, free ones at the solution
  Prior prior;
  Posterior posterior;
  /// kStatedNoise, or kResidualScaled when a channel's sigma was estimated
  /// from the residuals or chi2/dof exceeded what the stated sigmas allow
  /// (then the data information was divided by covariance_scale = chi2/dof),
  /// or kSandwich when the HAC estimate replaced it.
  CovarianceKind covariance_kind = CovarianceKind::kStatedNoise;
  double covariance_scale = 1.0;
  /// [noise] slip_correlation_time_s when it widened the covariance (0: the
  /// samples' slip errors independent), and its largest variance over the
  /// independent samples' (slip_correlation.h).
  double slip_correlation_time_s = 0.0;
  double slip_correlation_ratio = 1.0;
  int sandwich_bandwidth = 0;   ///< the HAC's L, in rows
  double sandwich_ratio = 1.0;  ///< its largest variance over the model-based (used above kSandwichZ sds)
  SolveOutcome solve;  ///< the last solve
  int total_iterations = 0;
  int solves = 0;
  std::array<ChannelReport, kNumChannels> channels;
  int samples_used = 0;
  int samples_without_channels = 0;  ///< skipped: no measured channel
  int samples_failed = 0;            ///< model evaluation failed at the solution
  int samples_with_input_noise = 0;  ///< whose residuals were whitened for input noise
  int input_noise_unresolved = 0;    ///< with input noise, but G could not be evaluated: left unwhitened
  InputNoiseMethod input_noise_method = InputNoiseMethod::kEffectiveVariance;  ///< the one used
  double max_equilibrium_error_N = 0.0;
  double chi2_per_dof = 0.0;
  int dof = 0;
  double slip_min = 0.0, slip_max = 0.0, load_min_N = 0.0, load_max_N = 0.0;
};

/// Fits; throws FitError for input that cannot be fitted.
FitResult fit_batch(FitInput input, const BatchFitSettings& settings = {});

/// Checks counts before a fit: the error text, or empty when fittable.
std::string missing_data_reason(const std::vector<FitSample>& samples, int free_count);

}  // namespace wtim::estimator
