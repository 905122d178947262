// The online soil estimator for the robot's soft real-time thread.
//
//   OnlineEstimator est;
//   if (!est.init(model, free, prior, noise, settings)) ...;   // allocates here only
//   loop: est.push(sample);                                   // O(1), no heap
//         if (est.solve_due()) est.update();                  // Ceres, bounded budget
//         const OnlineEstimate& e = est.estimate();
//
// push() gates physically impossible samples; update() checks the innovations
// of the new samples against the current estimate (outliers are flagged, the
// change detector is fed: change_detector.h), re-solves the window warm-started with the
// configured budget, and refreshes the estimate, its covariance and the
// quality flags.  Same input, same output: one thread, no clock in the logic
// (the time budget is off in tests; they bound iterations).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wtim/config/model_config.h"
#include "wtim/estimator/change_detector.h"
#include "wtim/estimator/fit_model.h"
#include "wtim/estimator/noise_model.h"
#include "wtim/estimator/posterior.h"
#include "wtim/estimator/prior.h"
#include "wtim/estimator/sample_gate.h"
#include "wtim/estimator/sample_window.h"
#include "wtim/estimator/window_solver.h"

namespace wtim::estimator {

struct ResidualTable;

/// A sample's input-noise whitening is re-evaluated when the estimate has
/// moved by more than this many posterior sigmas since (input_noise.h): G
/// is smooth in theta, and over one sigma it changes by far less than the
/// noise it describes, while re-evaluating every sample each update would
/// add a pass of Jets over the window.
constexpr double kRewhitenSigmas = 1.0;

struct OnlineSettings {
  int window_capacity = 200;
  int min_samples = 20;          ///< no solve below this many samples in the window
  /// The change detector's smallest reference: below this many samples in
  /// the window (after init, a reset or a detected change) it cannot run,
  /// and so no estimate is called converged (see refresh_estimate).
  int min_samples_after_change = 50;
  /// A solve whose window's chi2/dof exceeds this is not called converged.
  double converged_max_chi2_per_dof = 10.0;
  int solve_every_samples = 10;  ///< re-solve rate, in accepted samples
  double solve_period_s = 0.0;   ///< or by sample time, when > 0
  /// Per update while tracking: one Gauss-Newton-sized step (a large first
  /// trust region, see SolverBudget).  The start is last update's solution,
  /// 10 new samples away from this window's optimum, and the step lands on
  /// it to a small fraction of sigma (a test checks this).  Each iteration
  /// costs a pass of Jets over the window.  When Ceres rejects the step, the
  /// same update continues with `acquisition_budget`.
  SolverBudget budget{1, 0.005, 1e-6, 1e8};
  /// For the first solve after init, reset or a change, and in an update
  /// whose tracking step was rejected: a poor start needs more iterations and
  /// Ceres' cautious trust region.  Every other update uses `budget`.
  SolverBudget acquisition_budget{20, 0.05, 1e-8};
  ResidualSettings residual;
  GateSettings gate;
  ChangeSettings change;
  /// The sandwich (HAC) covariance over the window in time order, where it
  /// exceeds the model-based one (sandwich.h): block means and slowly
  /// drifting slip errors are shared by neighbouring samples.
  bool sandwich = true;
  /// What excitation_sufficient (LOW_EXCITATION) asks of each free parameter.
  AccuracyTargets accuracy = AccuracyTargets::from_parameter_table();
  /// A budgeted solve that stops on its iteration limit still counts as
  /// converged when one more Gauss-Newton step, predicted from the Jacobian
  /// at the solution, would lower the cost (1/2 chi^2) by at most this much:
  /// a step of d sigma lowers it by d^2 / 2, so 0.1 means the estimate is
  /// within about half a sigma of the window's optimum.
  double converged_cost_change = kConvergedCostChange;
  /// Or when that step would move no free parameter by more than this many
  /// posterior sigmas.
  double converged_step_sigmas = kConvergedStepSigmas;
  /// Multi-start (see multi_start.h) on the first solve after init, reset or
  /// a change, and again every `multi_start_every` solves while the window's
  /// residuals do not match the noise (a wrong basin); that interval doubles
  /// after each such multi-start that kept the estimate's basin, up to one
  /// window turnover.
  bool multi_start = true;
  int multi_start_every = 5;
};

struct OnlineEstimate {
  int size = 0;                                   ///< free parameters
  std::array<double, kMaxFreeParams> value_si{};  ///< indexed like FreeParameters
  std::array<double, kMaxFreeParams> std_si{};
  Eigen::Matrix<double, kMaxFreeParams, kMaxFreeParams> covariance_si =
      Eigen::Matrix<double, kMaxFreeParams, kMaxFreeParams>::Zero();
  bool valid = false;                  ///< at least one solve since init, reset or change
  /// The last solve converged, or ended near the window's optimum, with a fit
  /// that matches the noise to a factor and the change detector running.
  /// Not that 2 sigma is within the accuracy targets: trusted() adds that.
  bool converged = false;
  bool excitation_sufficient = false;  ///< every free parameter identifiable from the window
  bool residual_consistent = false;    ///< chi-square of the window matches the noise
  CovarianceKind covariance_kind = CovarianceKind::kStatedNoise;  ///< what covariance_si rests on
  double chi2_per_dof = 0.0;
  int window_samples = 0;        ///< samples in the last solve
  int iterations = 0;            ///< of the last update (tracking + acquisition after a rejected step)
  int jacobian_evaluations = 0;  ///< of the last update
  double solver_time_s = 0.0;    ///< of the last update (Ceres' own clock)
  std::uint64_t solves = 0;
  std::uint64_t tracking_fallbacks = 0;   ///< updates whose tracking step was rejected and that acquired again
  double slip_min = 0.0, slip_max = 0.0;  ///< range the window covered
  double load_min_N = 0.0, load_max_N = 0.0;

  bool trusted() const { return valid && converged && excitation_sufficient && residual_consistent; }
};

enum class PushResult { kAccepted, kRejected };

class OnlineEstimator {
 public:
  /// Allocates the window and the solver's scratch.  False (with error())
  /// for settings that cannot work.
  bool init(const ModelConfig& model, const FreeParameters& free, const Prior& prior, const NoiseConfig& noise,
            const OnlineSettings& settings);
  const std::string& error() const { return error_; }

  /// O(1), allocation-free: gate, resolve sigma, store.
  PushResult push(const FitSample& sample);
  bool solve_due() const;
  /// Innovations, change detection, one budgeted solve.  True if it solved.
  bool update();
  /// Back to the prior; the window is emptied.  Gate counts are kept.
  void reset();
  /// Restarts as after a detected change (back to the prior, the detector
  /// re-armed), with the window from the first sample at or after `time_s`,
  /// but counts no change.  After a change of the ground, the axles behind
  /// the leading one stay on the old soil until they reach its place: the
  /// caller, which knows the geometry and the distance travelled, restarts
  /// when the last one has.  Allocation-free.
  void restart_from(double time_s);

  const OnlineEstimate& estimate() const { return estimate_; }
  const GateCounts& gate_counts() const { return gate_counts_; }
  std::uint64_t changes_detected() const { return changes_; }
  std::uint64_t accepted() const { return sequence_; }
  /// The detector's statistic (>= 1 alarms), for traces.
  double change_statistic() const { return detector_.statistic(); }
  const ChangeDetector& change_detector() const { return detector_; }
  const FreeParameters& free() const { return model_.free; }
  /// The prior the window is fitted with (weak, config, class or commanded).
  const Prior& prior() const { return prior_; }
  const FitModel& model() const { return model_; }
  /// The sigma a sample's residual on `channel` has at the current estimate,
  /// as the fit weighs it: the channel's resolved sigma with the inputs'
  /// noise through the model at its sinkage `sinkage_m` (the innovation
  /// covariance's diagonal).  0 when the sample has no such channel.
  double residual_sigma(const FitSample& sample, Channel channel, double sinkage_m) const;
  int window_size() const { return window_.size(); }

 private:
  void resolve_sigma(FitSample* s) const;
  /// The config's input sigmas for the inputs the sample states none for.
  void resolve_input_sigma(FitSample* s) const;
  /// Re-evaluates the whitening of the gathered samples whose G was taken
  /// more than kRewhitenSigmas from the estimate, or with other sigmas.
  void refresh_whitening(int n);
  void check_innovations();
  bool score_at_reference(const FitSample& s, const ResidualWhitening& w, double sinkage_m, SampleScore* out) const;
  void restart_after_change(std::uint64_t onset_sequence);
  void restart_window(std::uint64_t first_sequence);
  /// The last solve's window, in-sample, as the detector's reference.
  void set_change_reference(int n, const ResidualTable& res);
  int gather();
  void scatter(int n);
  /// The budgeted solve of the gathered window: tracking once valid, and the
  /// acquisition budget at once when the tracking step is rejected.
  SolveOutcome solve(int n);
  static bool step_rejected(const SolveOutcome& o);
  void refresh_estimate(int n, const SolveOutcome& o, bool usable);
  /// Whether one more Gauss-Newton step would move theta by at most
  /// converged_step_sigmas, or lower the cost by at most converged_cost_change.
  bool near_optimum(const MarginalQuadratic& q, const Posterior& post) const;
  /// The covariance to report under a stated slip correlation (no sandwich),
  /// and in `added` what the correlation adds at the stated noise, for the
  /// change detector's error term.  Sets covariance_kind when it scales.
  Posterior correlated_posterior(const MarginalQuadratic& q, const Posterior& post, const ResidualTable& res, int n,
                                 Eigen::MatrixXd* added);

  FitModel model_;
  Prior prior_;
  NoiseConfig noise_;
  OnlineSettings settings_;
  std::string error_;

  SampleWindow window_;
  ChangeDetector detector_;
  GateCounts gate_counts_{};
  std::array<double, kMaxFreeParams> theta_{};
  OnlineEstimate estimate_;
  std::uint64_t sequence_ = 0;       ///< accepted samples so far
  std::uint64_t checked_up_to_ = 0;  ///< innovations checked for sequences below this
  /// The first sample of the current soil: init, reset or a change's onset.
  std::uint64_t acquired_from_ = 0;
  int since_solve_ = 0;
  double last_time_s_ = -1e300;
  double last_solve_time_s_ = -1e300;
  std::uint64_t changes_ = 0;
  int solves_since_multi_start_ = 0;
  /// multi_start_every, doubled after each wrong-basin multi-start that kept
  /// the estimate's basin, up to a window turnover (see update).
  int multi_start_interval_ = 5;
  std::array<double, kNumChannels> robust_sigma_{};  ///< for channels with no stated sigma
  std::array<double, kNumChannels> sum_sq_{};        ///< running, for the first provisional sigma
  std::array<double, kNumChannels> count_{};

  // Solver scratch, sized at init.
  std::vector<FitSample> samples_;
  std::vector<double> sinkage_;
  std::vector<int> slot_of_;
  std::vector<JacobianMemo*> memo_of_;
  std::vector<ResidualWhitening> whitening_;
  std::vector<NormalisedResidual> reference_;
};

}  // namespace wtim::estimator
