#include "wtim/estimator/online_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wtim/equilibrium.h"
#include "wtim/estimator/multi_start.h"
#include "wtim/estimator/posterior.h"
#include "wtim/estimator/residual_stats.h"
#include "wtim/estimator/sandwich.h"
#include "wtim/estimator/slip_correlation.h"
#include "wtim/estimator/window_solver.h"

namespace wtim::estimator {

namespace {
// The channels' resolution: no learned sigma goes below it, and the change
// detector resolves no innovation finer.
constexpr std::array<double, kNumChannels> kSigmaFloor = {1e-3, 1e-3, 1e-4, 1e-5};  // N, N, N m, m
constexpr double kProvisionalFraction = 0.05;  // 5 % of a channel's RMS until residuals say more
}  // namespace

bool OnlineEstimator::init(const ModelConfig& model, const FreeParameters& free, const Prior& prior,
                           const NoiseConfig& noise, const OnlineSettings& settings) {
  error_.clear();
  if (settings.min_samples < free.size() + 1) {
    error_ = "online.min_samples must be at least the number of free parameters + 1";
  } else if (settings.window_capacity < settings.min_samples) {
    error_ = "online.window must be at least online.min_samples";
  } else if (settings.min_samples_after_change > settings.window_capacity) {
    error_ = "online.min_samples_after_change must be at most online.window (" +
             std::to_string(settings.window_capacity) + "), not " + std::to_string(settings.min_samples_after_change);
  } else if (settings.solve_every_samples < 1) {
    error_ = "online.solve_every_samples must be >= 1";
  } else if (!(settings.solve_period_s >= 0.0 && std::isfinite(settings.solve_period_s))) {
    error_ = "online.solve_period_s must be a finite number >= 0 (0: by sample count only), not " +
             std::to_string(settings.solve_period_s);
  }
  if (!error_.empty()) return false;
  model_ = FitModel{model.params, model.options, free, settings.residual};
  prior_ = prior;
  noise_ = noise;
  settings_ = settings;
  ChangeSettings change = settings.change;
  change.min_reference = settings.min_samples_after_change;
  // The reference in use must predate the longest test's samples.
  const int longest = *std::max_element(change.test_lengths.begin(), change.test_lengths.end());
  change.reference_lag = (longest + settings.solve_every_samples - 1) / settings.solve_every_samples;
  change.outlier_scales = settings.gate.outlier_sigma;
  if (!detector_.allocate(change, settings.window_capacity, &error_)) return false;
  const auto cap = static_cast<std::size_t>(settings.window_capacity);
  if (!window_.allocate(settings.window_capacity)) return false;
  reference_.assign(cap, NormalisedResidual{});
  samples_.assign(cap, FitSample{});
  sinkage_.assign(cap, 0.0);
  slot_of_.assign(cap, 0);
  memo_of_.assign(cap, nullptr);
  whitening_.assign(cap, ResidualWhitening{});
  gate_counts_.fill(0);
  changes_ = 0;
  sequence_ = 0;
  reset();
  return true;
}

void OnlineEstimator::reset() {
  window_.clear();
  detector_.reset();
  multi_start_interval_ = settings_.multi_start_every;
  for (int i = 0; i < model_.free.size(); ++i)
    theta_[static_cast<std::size_t>(i)] = prior_.mean_si[static_cast<std::size_t>(i)];
  estimate_ = OnlineEstimate{};
  estimate_.size = model_.free.size();
  estimate_.value_si = theta_;
  estimate_.std_si = prior_.std_si;
  checked_up_to_ = sequence_;
  acquired_from_ = sequence_;
  since_solve_ = 0;
  robust_sigma_.fill(0.0);
  sum_sq_.fill(0.0);
  count_.fill(0.0);
}

PushResult OnlineEstimator::push(const FitSample& sample) {
  GateReason reason = GateReason::kCount;
  if (!physically_valid(sample, settings_.gate, last_time_s_, &reason)) {
    ++gate_counts_[static_cast<std::size_t>(reason)];
    return PushResult::kRejected;
  }
  last_time_s_ = sample.time_s;
  for (int c = 0; c < kNumChannels; ++c) {
    if (!sample.has(c)) continue;
    const auto i = static_cast<std::size_t>(c);
    sum_sq_[i] += sample.value[i] * sample.value[i];
    count_[i] += 1.0;
  }
  window_.push(sample, sequence_++);
  ++since_solve_;
  return PushResult::kAccepted;
}

bool OnlineEstimator::solve_due() const {
  if (window_.size() < settings_.min_samples || since_solve_ == 0) return false;
  if (since_solve_ >= settings_.solve_every_samples) return true;
  return settings_.solve_period_s > 0.0 && last_time_s_ - last_solve_time_s_ >= settings_.solve_period_s;
}

void OnlineEstimator::resolve_sigma(FitSample* s) const {
  for (int c = 0; c < kNumChannels; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (!s->has(c) || s->has_sigma[i]) continue;
    if (noise_.std[i] > 0.0) {
      s->sigma[i] = noise_.std[i];
    } else if (robust_sigma_[i] > 0.0) {
      s->sigma[i] = robust_sigma_[i];
    } else {
      const double rms = count_[i] > 0.0 ? std::sqrt(sum_sq_[i] / count_[i]) : 0.0;
      s->sigma[i] = std::max(kProvisionalFraction * rms, kSigmaFloor[i]);
    }
  }
}

void OnlineEstimator::resolve_input_sigma(FitSample* s) const {
  const InputNoiseConfig& in = noise_.input;
  double* sigma = s->input_sigma.data();
  if (!(sigma[static_cast<int>(Input::kSlip)] > 0.0)) sigma[static_cast<int>(Input::kSlip)] = in.slip_std;
  if (!(sigma[static_cast<int>(Input::kSlipAngle)] > 0.0)) sigma[static_cast<int>(Input::kSlipAngle)] = in.slip_angle_std_rad;
  if (!(sigma[static_cast<int>(Input::kLoad)] > 0.0)) sigma[static_cast<int>(Input::kLoad)] = in.load_std_N;
}

double OnlineEstimator::residual_sigma(const FitSample& sample, Channel channel, double sinkage_m) const {
  const auto c = static_cast<std::size_t>(channel);
  if (!sample.has(channel)) return 0.0;
  FitSample s = sample;
  resolve_sigma(&s);
  resolve_input_sigma(&s);
  ResidualWhitening w;
  if (!whiten_sample(model_.with(theta_.data()), model_.options, s, sinkage_m, &w)) return s.sigma[c];
  // At the measured load's equilibrium the load error is still in the
  // residual: its effective variance joins the whitening's.
  const auto i = static_cast<Eigen::Index>(c);
  const double load = (w.chol * w.load_response)(i);
  return std::sqrt((w.chol * w.chol.transpose())(i, i) + load * load);
}

void OnlineEstimator::check_innovations() {
  // Each new sample's innovation against the estimate of the last solve,
  // whose window did not hold it: the detector compares it with that
  // window's own residuals (change_detector.h).  The detector does not look
  // at chi2/dof, at "converged" or at identifiability: a change raises all
  // three, and a gate on them closed itself as soon as the first samples of
  // a new soil entered the window, so that a change missed by the first
  // update was never found (HIL scenario 2 at random).
  const Params<double> p = model_.with(theta_.data());
  SampleScore score;
  for (int i = 0; i < window_.size(); ++i) {
    WindowSlot& slot = window_.at(i);
    if (slot.sequence < checked_up_to_) continue;
    FitSample s = slot.sample;
    resolve_sigma(&s);
    resolve_input_sigma(&s);
    EquilibriumResult eq;
    const Status st = solve_equilibrium(p, model_.options, s.load_N, s.slip, s.slip_angle_rad, {}, &eq);
    slot.whitening.active = false;
    if (st.ok()) {
      slot.sinkage_m = eq.output.sinkage_m;  // the warm start of its latent sinkage
      whiten_sample(p, model_.options, s, eq.output.sinkage_m, &slot.whitening);
      slot.whitening.theta = theta_;
    }
    if (!detector_.ready()) continue;
    NormalisedResidual nr;
    double d = std::numeric_limits<double>::infinity();  // a sample the estimate cannot carry exceeds
    if (st.ok()) {
      const std::array<double, kNumChannels> pred = predicted_channels(p, model_.options, eq.output, s);
      std::array<double, kNumChannels> raw{};
      for (int c = 0; c < kNumChannels; ++c) {
        const auto k = static_cast<std::size_t>(c);
        raw[k] = s.has(c) ? pred[k] - s.value[k] : 0.0;
      }
      // The load's error profiled out, as in the window's residuals, whose
      // latent sinkage absorbs it (sample_cost.h): otherwise a stated load
      // noise made every innovation wider than the reference and alarmed.
      const std::array<double, kNumChannels> white = profile_load(slot.whitening, whiten(slot.whitening, raw));
      for (int c = 0; c < kNumChannels; ++c) {
        if (!s.has(c)) continue;
        const auto k = static_cast<std::size_t>(c);
        // Whitened when the inputs are noisy: the innovation's own covariance.
        nr.r[k] = slot.whitening.active ? white[k] : raw[k] / s.sigma[k];
        nr.present = static_cast<std::uint8_t>(nr.present | (1u << c));
      }
      d = detector_.distance(nr);
    }
    if (!st.ok() || detector_.outlier(nr)) {
      slot.outlier = true;
      ++gate_counts_[static_cast<std::size_t>(GateReason::kOutlier)];
    }
    // Only where the estimate was fitted: a sample beyond the window's slip
    // or load range is an extrapolation, and early on, when the window still
    // covers a narrow part of the sweep, such samples raised false alarms
    // (the default sim, 4 s in).  A new soil shows inside the range as well.
    if (s.slip < estimate_.slip_min || s.slip > estimate_.slip_max || s.load_N < estimate_.load_min_N ||
        s.load_N > estimate_.load_max_N) {
      continue;
    }
    // An outlier counts as one exceedance, but stays out of the score test,
    // as it stays out of the window: clipped by the Huber loss, a glitch's
    // score is still several sigma's worth, and two in ten samples alarmed.
    const bool scored = !slot.outlier && score_at_reference(s, slot.whitening, slot.sinkage_m, &score);
    if (detector_.update(d, scored ? &score : nullptr, slot.sequence)) {
      restart_after_change(detector_.onset());
      break;
    }
  }
  checked_up_to_ = sequence_;
}

bool OnlineEstimator::score_at_reference(const FitSample& s, const ResidualWhitening& w, double sinkage_m,
                                         SampleScore* out) const {
  // At the lagged reference's estimate, not the latest one: that reference's
  // window held none of the samples under test, while the latest estimate
  // has begun to follow a change and takes the innovations' drift with it.
  if (!detector_.score_ready()) return false;
  const int k = model_.free.size();
  std::array<double, kMaxFreeParams * kMaxFreeParams> information{}, output{};
  // Warm-started at the latest estimate's equilibrium, a few evaluations away.
  if (!sample_score(model_, s, detector_.score_theta().data(), &w, sinkage_m, out->score.data(), information.data(),
                    output.data()))
    return false;
  out->score.tail(kMaxFreeParams - k).setZero();
  out->information.setZero();
  out->information.topLeftCorner(k, k) = Eigen::Map<const Eigen::MatrixXd>(information.data(), k, k);
  out->output_information.setZero();
  out->output_information.topLeftCorner(k, k) = Eigen::Map<const Eigen::MatrixXd>(output.data(), k, k);
  return true;
}

void OnlineEstimator::restart_after_change(std::uint64_t onset_sequence) {
  // From the detector's change point: the first exceeding sample of the
  // split that best explains the alarming window (change_detector.cpp), so
  // that the new window holds the new soil's samples and few of the old.
  ++changes_;
  restart_window(onset_sequence);
}

void OnlineEstimator::restart_window(std::uint64_t first_sequence) {
  window_.drop_before(first_sequence);
  acquired_from_ = first_sequence;
  for (int i = 0; i < window_.size(); ++i) {
    window_.at(i).outlier = false;  // they were outliers of the old soil
    window_.at(i).sinkage_m = 0.0;
  }
  detector_.reset();
  multi_start_interval_ = settings_.multi_start_every;
  robust_sigma_.fill(0.0);
  for (int i = 0; i < model_.free.size(); ++i)
    theta_[static_cast<std::size_t>(i)] = prior_.mean_si[static_cast<std::size_t>(i)];
  const OnlineEstimate before = estimate_;
  estimate_ = OnlineEstimate{};
  estimate_.size = model_.free.size();
  estimate_.value_si = theta_;
  estimate_.std_si = prior_.std_si;
  estimate_.solves = before.solves;
  estimate_.tracking_fallbacks = before.tracking_fallbacks;
}

void OnlineEstimator::restart_from(double time_s) {
  std::uint64_t first = sequence_;  // none: an empty window
  for (int i = 0; i < window_.size(); ++i) {
    if (window_.at(i).sample.time_s >= time_s) {
      first = window_.at(i).sequence;
      break;
    }
  }
  restart_window(first);
}

void OnlineEstimator::set_change_reference(int n, const ResidualTable& res) {
  if (n == 0) {  // no reference from this solve
    detector_.set_reference(reference_.data(), 0, model_.free.size(), 0.0);
    return;
  }
  for (int i = 0; i < n; ++i) reference_[static_cast<std::size_t>(i)] = NormalisedResidual{};
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    for (std::size_t j = 0; j < res.normalised[k].size(); ++j) {
      NormalisedResidual& r = reference_[static_cast<std::size_t>(res.sample[k][j])];
      r.r[k] = res.normalised[k][j];
      r.present = static_cast<std::uint8_t>(r.present | (1u << c));
    }
  }
  // Samples the model could not evaluate have no residual: left out.
  const auto end = std::remove_if(reference_.begin(), reference_.begin() + n,
                                  [](const NormalisedResidual& r) { return r.present == 0; });
  const int m = static_cast<int>(end - reference_.begin());
  const double span_s = samples_[static_cast<std::size_t>(n - 1)].time_s - samples_[0].time_s;
  // Each channel's resolution, kSigmaFloor, in units of its mean sigma.
  std::array<double, kNumChannels> resolution{}, sigma_sum{}, count{};
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < kNumChannels; ++c) {
      if (!samples_[static_cast<std::size_t>(i)].has(c)) continue;
      sigma_sum[static_cast<std::size_t>(c)] += samples_[static_cast<std::size_t>(i)].sigma[static_cast<std::size_t>(c)];
      count[static_cast<std::size_t>(c)] += 1.0;
    }
  }
  for (std::size_t c = 0; c < resolution.size(); ++c)
    resolution[c] = count[c] > 0.0 ? kSigmaFloor[c] / (sigma_sum[c] / count[c]) : 0.0;
  detector_.set_reference(reference_.data(), m, model_.free.size(), n > 1 ? span_s / (n - 1) : 0.0, resolution);
}

int OnlineEstimator::gather() {
  int n = 0;
  for (int i = 0; i < window_.size(); ++i) {
    WindowSlot& slot = window_.at(i);
    if (slot.outlier) continue;
    const auto k = static_cast<std::size_t>(n);
    samples_[k] = slot.sample;
    resolve_sigma(&samples_[k]);
    resolve_input_sigma(&samples_[k]);
    sinkage_[k] = slot.sinkage_m;
    slot_of_[k] = i;
    memo_of_[k] = &slot.memo;
    ++n;
  }
  return n;
}

void OnlineEstimator::refresh_whitening(int n) {
  const Params<double> p = model_.with(theta_.data());
  const int k_free = model_.free.size();
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const FitSample& s = samples_[i];
    ResidualWhitening& w = window_.at(slot_of_[i]).whitening;
    if (!s.has_input_noise()) {
      w.active = false;
    } else {
      bool stale = !w.active || w.sigma != s.sigma;
      for (int j = 0; j < k_free && !stale; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        stale = std::abs(theta_[jj] - w.theta[jj]) > kRewhitenSigmas * estimate_.std_si[jj];
      }
      if (stale) {
        whiten_sample(p, model_.options, s, sinkage_[i], &w);
        w.theta = theta_;
      }
    }
    whitening_[i] = w;
  }
}

void OnlineEstimator::scatter(int n) {
  for (int k = 0; k < n; ++k) {
    window_.at(slot_of_[static_cast<std::size_t>(k)]).sinkage_m = sinkage_[static_cast<std::size_t>(k)];
  }
}

bool OnlineEstimator::update() {
  if (window_.size() == 0) return false;
  check_innovations();
  const int n = gather();
  if (n < settings_.min_samples) return false;
  const bool wrong_basin =
      estimate_.valid && !estimate_.residual_consistent && solves_since_multi_start_ >= multi_start_interval_;
  if (settings_.multi_start && (!estimate_.valid || wrong_basin)) {
    const std::array<double, kMaxFreeParams> best = best_start(model_, prior_, samples_.data(), n, theta_, {});
    if (best != theta_) {
      theta_ = best;
      for (int k = 0; k < n; ++k) sinkage_[static_cast<std::size_t>(k)] = 0.0;  // re-seat at the new start
      multi_start_interval_ = settings_.multi_start_every;
    } else if (wrong_basin) {
      // The estimate's basin was the best one: its residuals do not match
      // the noise for another reason (a misstated sigma, model error), and a
      // multi-start every few solves was wasted work, most of the update's
      // time when sigma is misstated.  Back off, but retry at least once per
      // window turnover, when the data are all new.
      const int turnover = std::max(settings_.multi_start_every, settings_.window_capacity / settings_.solve_every_samples);
      multi_start_interval_ = std::min(2 * multi_start_interval_, turnover);
    }
    solves_since_multi_start_ = 0;
  }
  ++solves_since_multi_start_;
  initialise_sinkages(model_, theta_.data(), samples_.data(), n, sinkage_.data());
  refresh_whitening(n);
  const SolveOutcome o = solve(n);
  scatter(n);
  // A rejected step did not move theta: that is not "settled".
  refresh_estimate(n, o, o.usable && !step_rejected(o));
  since_solve_ = 0;
  last_solve_time_s_ = last_time_s_;
  return true;
}

bool OnlineEstimator::step_rejected(const SolveOutcome& o) {
  return o.iterations > 0 && o.successful_steps == 0 && !o.converged;
}

SolveOutcome OnlineEstimator::solve(int n) {
  const bool tracking = estimate_.valid;
  SolveOutcome o = solve_window(model_, prior_, tracking ? settings_.budget : settings_.acquisition_budget,
                                samples_.data(), n, theta_.data(), sinkage_.data(), memo_of_.data(), nullptr,
                                whitening_.data());
  if (!tracking || !step_rejected(o)) return o;
  // The window's optimum is too far for one Gauss-Newton step of theta and
  // the linearised sinkages (the stiff F_z = W residual bends away from it):
  // after a poor first window, every such step was rejected and the estimate
  // stood still for seconds.  Acquire from the same start in this update;
  // it is where Ceres left theta, so the memo answers its start point.
  ++estimate_.tracking_fallbacks;
  const SolveOutcome tracked = o;
  o = solve_window(model_, prior_, settings_.acquisition_budget, samples_.data(), n, theta_.data(), sinkage_.data(),
                   memo_of_.data(), nullptr, whitening_.data());
  o.iterations += tracked.iterations;
  o.jacobian_evaluations += tracked.jacobian_evaluations;
  o.residual_evaluations += tracked.residual_evaluations;
  o.solver_time_s += tracked.solver_time_s;
  o.initial_cost = tracked.initial_cost;
  return o;
}

bool OnlineEstimator::near_optimum(const MarginalQuadratic& q, const Posterior& post) const {
  return gauss_newton_step(q.gradient, post, prior_, theta_.data())
      .near_optimum(settings_.converged_step_sigmas, settings_.converged_cost_change);
}

Posterior OnlineEstimator::correlated_posterior(const MarginalQuadratic& q, const Posterior& post,
                                                const ResidualTable& res, int n, Eigen::MatrixXd* added) {
  const int k = model_.free.size();
  const Eigen::MatrixXd meat =
      correlated_slip_meat(samples_.data(), n, q.slip_scores.data(), k, noise_.input.slip_correlation_time_s);
  const Eigen::MatrixXd widened = with_correlated_slip(post.covariance_si, meat, 1.0);
  *added = widened - post.covariance_si;
  // Without the sandwich nothing else looks at the residuals' size.  As in
  // the batch fit: residuals wider than the stated noise allows weigh the
  // data less, by chi2/dof; narrower ones leave the sigma conservative.
  // (FJS-1, rho 0.9, sigma stated x 0.5: 334 estimates outside the bounds
  // were flagged identifiable on the stated sigma.)
  if (!chi2_above_noise(res.chi2, res.measurements - k))
    return with_covariance(post, widened, prior_, model_.free, theta_.data(), settings_.accuracy);
  const double chi2_per_dof = res.chi2_per_dof(k);
  const Posterior scaled =
      analyse_posterior(q.information / chi2_per_dof, prior_, model_.free, theta_.data(), settings_.accuracy);
  estimate_.covariance_kind = CovarianceKind::kResidualScaled;
  return with_covariance(post, with_correlated_slip(scaled.covariance_si, meat, chi2_per_dof), prior_, model_.free,
                         theta_.data(), settings_.accuracy);
}

void OnlineEstimator::refresh_estimate(int n, const SolveOutcome& o, bool usable) {
  // A stated slip correlation (slip_correlation.h) widens the covariance in
  // place of the HAC sandwich, as in the batch fit.
  const double tau = noise_.input.slip_correlation_time_s;
  const bool correlated =
      tau > 0.0 && std::any_of(whitening_.begin(), whitening_.begin() + n, [](const ResidualWhitening& w) { return w.active; });
  // The scores serve the sandwich and the change detector's score test.
  const MarginalQuadratic q = marginal_quadratic(model_, samples_.data(), n, theta_.data(), sinkage_.data(),
                                                 memo_of_.data(), whitening_.data(), true, correlated);
  const Posterior post = analyse_posterior(q.information, prior_, model_.free, theta_.data(), settings_.accuracy);
  // What is reported: the sandwich where it exceeds the model-based
  // covariance.  The convergence tests below keep the model-based one: it is
  // the Gauss-Newton model of this window's cost.
  Posterior reported = post;
  estimate_.covariance_kind = CovarianceKind::kStatedNoise;
  const int k = model_.free.size();
  const ResidualTable res =
      residual_table(model_, theta_.data(), samples_.data(), n, sinkage_.data(), memo_of_.data(), whitening_.data());
  Eigen::MatrixXd correlation_added;
  if (correlated) reported = correlated_posterior(q, post, res, n, &correlation_added);
  if (settings_.sandwich && !correlated && q.scores.rows() == n) {
    const Sandwich hac = sandwich_covariance(post.covariance_si, prior_, q.scores.data(), n, model_.free.size());
    if (hac.used) {
      reported = with_covariance(post, hac.covariance_si, prior_, model_.free, theta_.data(), settings_.accuracy);
      estimate_.covariance_kind = CovarianceKind::kSandwich;
    }
  }
  const int iterations = o.iterations;
  // Optimal for its window is not enough to be called converged.  A fit that
  // misses the data by more than converged_max_chi2_per_dof times the noise
  // is a wrong fit (a window that mixed two soils: 45-80).  And no estimate
  // is called converged while the change detector cannot run on it: after
  // init, a reset or a change the first windows are short, each fitted well
  // with a sigma that looks tight while the estimate still walks from one
  // soil to the other (HIL scenario 2: phi 34.0 +- 0.9 deg on the way from
  // 37.2 to 30 with 30 samples; inside the bounds from about 50), and
  // nothing would notice a change under them.
  //
  // Identifiability (excitation_sufficient) is not asked here, though it
  // would keep most estimates outside the bounds from being called converged
  // (grid: 5055 -> 209 of 136 685): the MuJoCo rover's sigma is conservative
  // (at its old 1 ms step c's sandwich sigma was four times its scatter), and
  // there no estimate was converged at all (100 % -> 0 % from 20 s on).
  // docs/estimator.md.
  const bool fits = res.chi2_per_dof(k) <= settings_.converged_max_chi2_per_dof;
  const bool optimal = o.converged || (usable && near_optimum(q, post));
  // Only a solve that ended at its window's optimum is a reference for the
  // exceedance count, as for the score test below: the count's tau is the
  // quantile of in-sample residuals at the optimum.  Short of it the
  // residuals carry the estimate's walk from its start, not the noise, and
  // new samples that the walk had not reached exceed it.  On the MuJoCo
  // rover the first 14 solves (to 4.4 s) stopped short, walking from c 0,
  // phi 4 deg, K 0.7 mm, and the count alarmed on the axle split's first
  // samples at 4.7-6.6 s on an unchanged soil (10 of 10 exceeding).  An
  // empty reference keeps the lag in step (the detector does not run on it).
  set_change_reference(post.well_posed && optimal ? n : 0, res);
  const bool converged = post.well_posed && detector_.ready() && fits && optimal;
  // Only a solve that ended at its window's optimum is a reference for the
  // score test: new samples' scores at any other point share the gradient's
  // mean, and while the estimate still walked from its generic start the
  // test alarmed in 5 of 21 clay runs.  And only once the window has turned
  // over since the soil was acquired: the first window holds the start of
  // the drive (the rover's ramp at zero slip), its estimate moved by 3 sigma
  // within a second as the sweep entered it, and the test alarmed at 8.7 s
  // on an unchanged soil (RoverAsHilPlant).
  const bool turned_over =
      window_.size() > 0 && window_.at(0).sequence >= acquired_from_ + static_cast<std::uint64_t>(settings_.window_capacity);
  if (post.well_posed && optimal && turned_over) {
    // The estimate's error, for the score test (score_test.h): what a stated
    // slip correlation adds, since the window's own scores miss the slow
    // errors the fit absorbed (FJS-1, AR(1) slip error rho 0.9: 24 false
    // alarms per hour without it), and the sandwich where it was used.
    // The output/input split of the noise (score_test.h) only where the
    // slip errors are white: under a stated correlation the window's scores
    // hold the slow input errors only in part (the fit absorbed the rest), so
    // the input factor measured from them is low and the new samples' input
    // noise exceeds it (rho 0.9 at sigma x 0.5: 9 false alarms with the
    // split against 2 without, in 6 h).
    const bool split = !correlated;
    const bool sandwich = estimate_.covariance_kind == CovarianceKind::kSandwich;
    detector_.set_reference_scores(ScoreWindow{q.scores.data(), n, k, q.information.data(),
                                               post.covariance_si.data(), theta_.data(),
                                               sandwich ? reported.covariance_si.data() : nullptr,
                                               correlated ? correlation_added.data() : nullptr,
                                               split ? q.output_information.data() : nullptr,
                                               split ? q.information_diagonals.data() : nullptr,
                                               split ? q.output_diagonals.data() : nullptr});
  }
  estimate_.value_si = theta_;
  estimate_.covariance_si.setZero();
  estimate_.covariance_si.topLeftCorner(k, k) = reported.covariance_si;
  for (int i = 0; i < k; ++i) estimate_.std_si[static_cast<std::size_t>(i)] = reported.std_si[i];
  estimate_.valid = true;
  estimate_.converged = converged;
  estimate_.excitation_sufficient = reported.all_identifiable();
  estimate_.chi2_per_dof = res.chi2_per_dof(k);
  estimate_.residual_consistent = chi2_consistent(res.chi2, res.measurements - k);
  estimate_.window_samples = n;
  estimate_.iterations = iterations;
  estimate_.jacobian_evaluations = o.jacobian_evaluations;
  estimate_.solver_time_s = o.solver_time_s;
  ++estimate_.solves;
  estimate_.slip_min = estimate_.load_min_N = 1e300;
  estimate_.slip_max = estimate_.load_max_N = -1e300;
  for (int i = 0; i < n; ++i) {
    const FitSample& s = samples_[static_cast<std::size_t>(i)];
    estimate_.slip_min = std::min(estimate_.slip_min, s.slip);
    estimate_.slip_max = std::max(estimate_.slip_max, s.slip);
    estimate_.load_min_N = std::min(estimate_.load_min_N, s.load_N);
    estimate_.load_max_N = std::max(estimate_.load_max_N, s.load_N);
  }
  for (int c = 0; c < kNumChannels; ++c) {  // channels without a stated sigma learn it from the residuals
    const auto i = static_cast<std::size_t>(c);
    if (noise_.std[i] > 0.0 || res.raw[i].size() < static_cast<std::size_t>(2 * k)) continue;
    const double sigma = robust_sigma(res.raw[i]);
    if (sigma > 0.0) robust_sigma_[i] = std::max(sigma, kSigmaFloor[i]);
  }
}

}  // namespace wtim::estimator
