#include "wtim/lab/diagnose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <sstream>

#include "wtim/estimator/prior.h"
#include "wtim/lab/prediction_sigma.h"

namespace wtim::lab {

using estimator::FitSample;
using estimator::FreeParameters;

namespace {

/// A held-out error above this many sigmas is not "near the noise".
constexpr double kNearNoise = 2.0;
constexpr std::size_t kDecisivePoints = 5;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

estimator::FitResult fit(const ModelConfig& model, const FreeParameters& free, const estimator::NoiseConfig& noise,
                         const std::vector<FitSample>& samples, const DiagnoseSettings& settings) {
  estimator::FitInput in;
  in.model = model;
  in.free = free;
  in.prior = settings.prior ? settings.prior(free, model.params) : estimator::weak_prior(free, model.params);
  in.noise = noise;
  in.samples = samples;
  estimator::FitResult r = estimator::fit_batch(in, settings.fit);
  // A failed fit is never a result: a failed candidate is not scored (and so
  // never recommended), a failed baseline is an error (issue 14, item 4).
  if (r.failed) throw estimator::FitError("the fit failed: " + r.failure);
  return r;
}

/// What one model needs to be scored: its start, its free set, and how to
/// make the start of a fold's fit from that fold's baseline.
struct Contender {
  std::string name;
  ModelConfig full;  ///< the full-data fit (params), once made
  Eigen::MatrixXd covariance_si;  ///< of the full-data fit's free parameters
  std::vector<bool> identifiable;  ///< of each free parameter, by the full-data fit
  FreeParameters free;
  std::function<ModelConfig(const Params<double>& baseline)> start_from;
  bool ok = true;
  std::string error;
  int start_index = 0;
};

/// One candidate's contender: the effect switched on over the baseline's
/// full-data fit, from the start point whose full-data fit is best.
Contender candidate(const LabEffect& e, const FreeParameters& base_free, const ModelConfig& baseline,
                    const std::vector<FitSample>& samples, const DiagnoseSettings& st) {
  Contender c;
  c.name = e.name;
  try {
    c.free = candidate_free(base_free, e);
  } catch (const std::exception& ex) {
    c.ok = false;
    c.error = ex.what();
    return c;
  }
  const std::size_t starts = e.alternative_starts.size() + 1;
  double best_chi2 = 1e300;
  for (std::size_t a = 0; a < starts; ++a) {
    ModelConfig trial = baseline;
    e.enable(&trial);
    if (a > 0) e.alternative_starts[a - 1](&trial);
    try {
      if (st.progress) st.progress("fitting " + e.name + " (start " + std::to_string(a + 1) + ") on all samples");
      ModelConfig fitted = trial;
      const estimator::FitResult f = fit(trial, c.free, {}, samples, st);
      fitted.params = f.params;
      int n = 0;
      const double z = normalised_rms(samples, evaluate_samples(fitted, samples), &n);
      if (std::isfinite(z) && z * z * n < best_chi2) {
        best_chi2 = z * z * n;
        c.full = fitted;
        c.covariance_si = f.posterior.covariance_si;
        c.identifiable = f.posterior.identifiable;
        c.start_index = static_cast<int>(a);
      }
    } catch (const std::exception& ex) {
      c.error = ex.what();  // a start the fit cannot use: try the next
    }
  }
  c.ok = best_chi2 < 1e300;
  const LabEffect* effect = &e;
  const int index = c.start_index;
  c.start_from = [effect, index, options = baseline](const Params<double>& fold_baseline) {
    ModelConfig m = options;  // a copy: `baseline` lives in a vector that grows
    m.params = fold_baseline;
    effect->enable(&m);
    if (index > 0) effect->alternative_starts[static_cast<std::size_t>(index - 1)](&m);
    return m;
  };
  return c;
}

/// The sigmas the scores use, per channel: stated by the samples (noise
/// columns), else the scatter of repeats within design points, else
/// (kBestCandidateResiduals) the baseline's robust residual sigma for now,
/// replaced by the best model's once every model is fitted.
void set_scoring_sigmas(const estimator::FitResult& base, const std::vector<int>& groups, DiagnoseResult* r,
                        std::vector<FitSample>* samples) {
  const RepeatScatter repeats = repeat_scatter(*samples, groups);
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    bool stated = true, any = false;
    for (const FitSample& s : *samples) {
      if (!s.has(c)) continue;
      any = true;
      stated = stated && s.has_sigma[k] && s.sigma[k] > 0.0;
    }
    if (!any) {
      r->sigma_source[k] = ScoringSigmaSource::kNone;
      continue;
    }
    double sigma = 0.0;
    if (stated) {
      r->sigma_source[k] = ScoringSigmaSource::kStated;
    } else if (repeats.dof[k] >= kMinRepeatDof && repeats.sigma[k] > 0.0) {
      r->sigma_source[k] = ScoringSigmaSource::kRepeatScatter;
      sigma = repeats.sigma[k];
    } else {
      r->sigma_source[k] = ScoringSigmaSource::kBestCandidateResiduals;
      sigma = base.channels[k].sigma;
    }
    r->scoring_sigma[k] = sigma;
    for (FitSample& s : *samples) {
      if (!s.has(c) || stated) continue;
      s.sigma[k] = sigma;
      s.has_sigma[k] = sigma > 0.0;
      if (!(sigma > 0.0)) s.present = static_cast<std::uint8_t>(s.present & ~(1u << c));  // no scale: drop
    }
  }
}

/// A channel without stated noise or repeats: the sigma of the model that
/// fits it best on the full data (never the residual of each model under test).
void finish_residual_sigmas(const std::vector<Contender>& models, DiagnoseResult* r, std::vector<FitSample>* samples) {
  const bool needed = std::any_of(r->sigma_source.begin(), r->sigma_source.end(), [](ScoringSigmaSource s) {
    return s == ScoringSigmaSource::kBestCandidateResiduals;
  });
  if (!needed) return;
  // Each model's full-data residual RMS per channel (in the channel's unit: no sigma enters).
  std::array<double, kNumChannels> best;
  best.fill(1e300);
  for (const Contender& m : models) {
    if (!m.ok) continue;
    const std::vector<SampleEvaluation> e = evaluate_samples(m.full, *samples);
    for (int c = 0; c < kNumChannels; ++c) {
      const auto k = static_cast<std::size_t>(c);
      double sq = 0.0;
      int n = 0;
      for (std::size_t i = 0; i < samples->size(); ++i) {
        if (!(*samples)[i].has(c) || !e[i].ok()) continue;
        sq += e[i].residual[k] * e[i].residual[k];
        ++n;
      }
      if (n > 0) best[k] = std::min(best[k], std::sqrt(sq / n));
    }
  }
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (r->sigma_source[k] != ScoringSigmaSource::kBestCandidateResiduals) continue;
    if (!(best[k] < 1e300) || !(best[k] > 0.0)) continue;
    r->scoring_sigma[k] = best[k];
    for (FitSample& s : *samples) {
      if (s.has(c)) s.sigma[k] = best[k];
    }
  }
}

/// The held-out score of one model: each fold's fit starts from that fold's
/// own baseline fit (nothing from the held-out rows), and its priors are
/// centred there.
ModelScore score(const Contender& m, const std::vector<Params<double>>& fold_baselines, const std::vector<FitSample>& samples,
                 const std::vector<int>& fold, const std::vector<int>& groups, int group_count,
                 const DiagnoseSettings& st, std::vector<Params<double>>* fold_fits = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  ModelScore s;
  s.effect = m.name;
  s.free = m.free.ids();
  s.model = m.full;
  s.covariance_si = m.covariance_si;
  s.identifiable = m.identifiable;
  s.start_index = m.start_index;
  s.held_out.resize(group_count);
  if (!m.ok) {
    s.error = m.error;
    return s;
  }
  try {
    const double rms = normalised_rms(samples, evaluate_samples(s.model, samples), &s.measurements);
    s.chi2 = rms * rms * s.measurements;
    const double k = m.free.size();
    s.aic = s.chi2 + 2.0 * k;
    s.bic = s.chi2 + k * std::log(std::max(1, s.measurements));
    std::array<double, kNumChannels> sq{};
    std::array<int, kNumChannels> cnt{};
    for (int f = 0; f < st.folds; ++f) {
      std::vector<FitSample> train, test;
      std::vector<int> test_groups;
      for (std::size_t i = 0; i < samples.size(); ++i) {
        if (fold[i] == f) {
          test.push_back(samples[i]);
          test_groups.push_back(groups[i]);
        } else {
          train.push_back(samples[i]);
        }
      }
      if (test.empty()) continue;
      if (st.progress) st.progress("fitting " + m.name + ", fold " + std::to_string(f + 1) + "/" + std::to_string(st.folds));
      ModelConfig fitted = m.start_from(fold_baselines[static_cast<std::size_t>(f)]);
      fitted.params = fit(fitted, m.free, {}, train, st).params;
      if (fold_fits != nullptr) (*fold_fits)[static_cast<std::size_t>(f)] = fitted.params;
      const std::vector<SampleEvaluation> e = evaluate_samples(fitted, test);
      for (std::size_t i = 0; i < test.size(); ++i) {
        if (!e[i].ok()) {
          ++s.cv_failed;
          continue;
        }
        const auto g = static_cast<std::size_t>(test_groups[i]);
        for (int c = 0; c < kNumChannels; ++c) {
          if (!test[i].has(c)) continue;
          const auto kc = static_cast<std::size_t>(c);
          sq[kc] += e[i].residual[kc] * e[i].residual[kc];
          ++cnt[kc];
          const double z2 = std::pow(e[i].residual[kc] / test[i].sigma[kc], 2);
          s.held_out.sq_z[g] += z2;
          ++s.held_out.n[g];
          s.held_out.sq_z_channel[kc][g] += z2;
          ++s.held_out.n_channel[kc][g];
        }
      }
    }
    for (std::size_t c = 0; c < kNumChannels; ++c) s.cv_rms[c] = cnt[c] > 0 ? std::sqrt(sq[c] / cnt[c]) : 0.0;
    s.cv_score = held_out_score(s.held_out);
    s.ok = s.measurements > 0 && std::accumulate(s.held_out.n.begin(), s.held_out.n.end(), 0) > 0;
    if (!s.ok) s.error = "no held-out sample could be evaluated";
  } catch (const std::exception& e) {
    s.ok = false;
    s.error = e.what();
  }
  s.seconds = seconds_since(t0);
  return s;
}

/// The design points where `a` and `b` (full-data fits) differ most in sigmas.
void decisive_points(const ModelScore& a, const ModelScore& b, const std::vector<FitSample>& samples,
                     std::vector<DecisivePoint>* out) {
  const std::vector<SampleEvaluation> ea = evaluate_samples(a.model, samples), eb = evaluate_samples(b.model, samples);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!ea[i].ok() || !eb[i].ok()) continue;
    for (int c = 0; c < kNumChannels; ++c) {
      const auto k = static_cast<std::size_t>(c);
      if (!samples[i].has(c) || !(samples[i].sigma[k] > 0.0)) continue;
      const double sep = std::abs(ea[i].predicted[k] - eb[i].predicted[k]) / samples[i].sigma[k];
      out->push_back({samples[i].slip, samples[i].slip_angle_rad / kDegToRad, samples[i].load_N, kChannelColumns[k], sep});
    }
  }
  std::sort(out->begin(), out->end(), [](const DecisivePoint& x, const DecisivePoint& y) {
    return x.separation_sigma > y.separation_sigma;
  });
  // One entry per design point and channel.
  std::vector<DecisivePoint> unique;
  for (const DecisivePoint& p : *out) {
    const bool seen = std::any_of(unique.begin(), unique.end(), [&](const DecisivePoint& q) {
      return std::abs(q.slip - p.slip) < 0.005 && std::abs(q.slip_angle_deg - p.slip_angle_deg) < 0.05 &&
             q.channel == p.channel;
    });
    if (!seen) unique.push_back(p);
    if (unique.size() == kDecisivePoints) break;
  }
  *out = unique;
}

std::string worst_regimes(const ResidualAnalysis& a) {
  std::vector<std::pair<double, std::string>> bins;
  for (const std::vector<BinStats>* set : {&a.by_slip_angle, &a.by_slip}) {
    for (const BinStats& b : *set) {
      double z = 0.0;
      for (const ChannelStats& c : b.channels) z = std::max(z, c.rms_normalised);
      if (b.samples > 0) bins.push_back({z, b.label});
    }
  }
  std::sort(bins.rbegin(), bins.rend());
  std::string out;
  for (std::size_t i = 0; i < bins.size() && i < 3; ++i) {
    out += (i ? "; " : "") + bins[i].second + " (RMS z " + fmt(bins[i].first) + ")";
  }
  return out;
}

/// SEs, ties, plausibility and the recommendation (candidates sorted).
void decide(const DiagnoseSettings& st, const std::vector<FitSample>& samples, DiagnoseResult* r) {
  for (ModelScore& c : r->candidates) {
    if (c.ok) c.implausible = implausibilities(c.model, c.free, st.library, st.prior_class, &c.identifiable);
    if (c.ok) c.cv_score_se_vs_baseline = paired_score_se(c.held_out, r->baseline.held_out);
  }
  r->baseline.implausible =
      implausibilities(r->baseline.model, r->baseline.free, st.library, st.prior_class, &r->baseline.identifiable);
  std::stable_sort(r->candidates.begin(), r->candidates.end(), [](const ModelScore& a, const ModelScore& b) {
    if (a.ok != b.ok) return a.ok;
    if (a.ok && a.plausible() != b.plausible()) return a.plausible();
    return a.cv_score < b.cv_score;
  });
  r->verdict = "no candidate explains the residual";
  if (r->candidates.empty() || !r->candidates.front().ok || !r->candidates.front().plausible()) {
    if (!r->candidates.empty() && r->candidates.front().ok) {
      r->verdict = "no candidate explains the residual with plausible parameters (best: " + r->candidates.front().effect +
                   ", which acts as a proxy for something else)";
    }
  } else {
    const ModelScore& best = r->candidates.front();
    for (std::size_t i = 1; i < r->candidates.size(); ++i) {
      ModelScore& c = r->candidates[i];
      if (!c.ok) continue;
      c.cv_score_se = paired_score_se(c.held_out, best.held_out);
      c.tied = c.plausible() && c.cv_score - best.cv_score <= c.cv_score_se;
      if (c.tied) r->tied.push_back(c.effect);
    }
    const double gain = 1.0 - best.cv_score / r->baseline.cv_score;
    const double bic_drop = r->baseline.bic - best.bic;
    const bool beats_baseline = gain >= st.min_cv_improvement && bic_drop >= st.min_bic_drop &&
                                r->baseline.cv_score - best.cv_score > best.cv_score_se_vs_baseline;
    const std::string evidence = "held-out normalised RMS " + fmt(r->baseline.cv_score) + " -> " + fmt(best.cv_score) +
                                 " (" + fmt(100.0 * gain) + " % lower, SE " + fmt(best.cv_score_se_vs_baseline) +
                                 "), BIC lower by " + fmt(bic_drop);
    if (!beats_baseline) {
      r->verdict += " (best: " + best.effect + ", " + evidence + ")";
      r->tied.clear();
    } else if (!r->tied.empty()) {
      r->tied.insert(r->tied.begin(), best.effect);
      std::string names;
      for (std::size_t i = 0; i < r->tied.size(); ++i) {
        names += (i == 0 ? "" : i + 1 == r->tied.size() ? " or " : ", ") + r->tied[i];
      }
      r->verdict = "these data cannot tell " + names + " apart: their held-out errors lie within one standard error (" +
                   evidence + " for " + best.effect + "); the design points in decisive_points would decide";
      for (std::size_t i = 1; i < r->candidates.size(); ++i) {
        if (r->candidates[i].tied) decisive_points(best, r->candidates[i], samples, &r->decisive_points);
      }
    } else {
      r->recommended = 0;
      r->verdict = best.effect + ": " + evidence;
    }
  }
  if (!r->baseline.plausible()) r->verdict += "; the baseline's own fit is implausible";
}

void channel_verdicts(DiagnoseResult* r) {
  for (int c = 0; c < kNumChannels; ++c) {
    ChannelVerdict& v = r->by_channel[static_cast<std::size_t>(c)];
    const double base = held_out_score(r->baseline.held_out, c);
    v.measured = base > 0.0;
    if (!v.measured) continue;
    v.baseline_cv_rms = base;
    v.best = "baseline";
    v.best_cv_rms = base;
    const ModelScore* best = nullptr;
    for (const ModelScore& m : r->candidates) {
      if (!m.ok || !m.plausible()) continue;
      const double s = held_out_score(m.held_out, c);
      if (s < v.best_cv_rms) v.best_cv_rms = s, v.best = m.effect, best = &m;
    }
    v.improvement = 1.0 - v.best_cv_rms / base;
    v.se = best != nullptr ? paired_score_se(best->held_out, r->baseline.held_out, c) : 0.0;
    if (best == nullptr) {
      v.words = "no candidate predicts it better than the baseline";
    } else if (base - v.best_cv_rms <= v.se) {
      v.words = v.best + " is no better than the baseline within one standard error";
    } else {
      v.words = v.best + " lowers its held-out error by " + fmt(100.0 * v.improvement) + " %";
    }
    if (v.best_cv_rms > kNearNoise) v.words += "; still " + fmt(v.best_cv_rms) + " sigmas from the data";
  }
}

}  // namespace

DiagnoseResult diagnose(const ModelConfig& model, const estimator::NoiseConfig& noise, std::vector<FitSample> samples,
                        const DiagnoseSettings& settings) {
  if (settings.folds < 2) throw std::invalid_argument("diagnose: folds must be >= 2");
  DiagnoseResult r;
  r.samples = static_cast<int>(samples.size());
  const FreeParameters base_free = FreeParameters::parse(settings.free_list);

  // 1. The baseline, as `wtim fit` fits it, for the provisional sigmas.
  if (settings.progress) settings.progress("fitting the baseline");
  const estimator::FitResult base = fit(model, base_free, noise, samples, settings);
  const std::vector<int> groups = design_groups(samples, settings.groups);
  r.groups = groups.empty() ? 0 : *std::max_element(groups.begin(), groups.end()) + 1;
  set_scoring_sigmas(base, groups, &r, &samples);
  const std::vector<int> fold = group_folds(groups, settings.folds, settings.seed);

  // 2. Every model on the full data: the baseline, then each candidate not in the config.
  std::vector<Contender> models;
  Contender b;
  b.name = "baseline";
  b.free = base_free;
  b.full = model;
  const estimator::FitResult base_fit = fit(model, base_free, {}, samples, settings);
  b.full.params = base_fit.params;
  b.covariance_si = base_fit.posterior.covariance_si;
  b.identifiable = base_fit.posterior.identifiable;
  b.start_from = [&model](const Params<double>&) { return model; };  // the baseline's folds start from the config
  models.push_back(b);
  for (const LabEffect& e : effect_catalogue()) {
    if (e.is_enabled(model)) continue;
    if (std::find(settings.excluded.begin(), settings.excluded.end(), e.name) != settings.excluded.end()) continue;
    if (!settings.candidates.empty() &&
        std::find(settings.candidates.begin(), settings.candidates.end(), e.name) == settings.candidates.end()) {
      continue;
    }
    models.push_back(candidate(e, base_free, models.front().full, samples, settings));
  }
  finish_residual_sigmas(models, &r, &samples);

  // 3. Held-out scores over the same grouped folds; candidates start each fold from that fold's baseline.
  std::vector<Params<double>> fold_baselines(static_cast<std::size_t>(settings.folds), model.params);
  r.baseline = score(models.front(), fold_baselines, samples, fold, groups, r.groups, settings, &fold_baselines);
  if (!r.baseline.ok) throw estimator::FitError("diagnose: the baseline cannot be scored: " + r.baseline.error);
  for (std::size_t i = 1; i < models.size(); ++i) {
    r.candidates.push_back(score(models[i], fold_baselines, samples, fold, groups, r.groups, settings));
  }
  r.baseline_eval = evaluate_samples(r.baseline.model, samples);
  r.baseline_analysis = analyse_residuals(samples, r.baseline_eval, model.params.radius_m());

  // 4. What the scores can say.
  decide(settings, samples, &r);
  channel_verdicts(&r);
  const ModelConfig& after = r.recommended >= 0 ? r.candidates.front().model : r.baseline.model;
  r.after_eval = evaluate_samples(after, samples);
  const ModelScore& after_score_of = r.recommended >= 0 ? r.candidates.front() : r.baseline;
  r.baseline_prediction_sigma =
      prediction_sigma(r.baseline.model, base_free, r.baseline.covariance_si, samples, r.baseline_eval);
  r.after_prediction_sigma = prediction_sigma(after, FreeParameters::of(after_score_of.free),
                                              after_score_of.covariance_si, samples, r.after_eval);
  r.after_analysis = analyse_residuals(samples, r.after_eval, model.params.radius_m());
  const double after_score = r.recommended >= 0 ? r.candidates.front().cv_score : r.baseline.cv_score;
  if (after_score > kNearNoise) {
    r.verdict += ". No candidate brings the held-out error near the noise (" + fmt(after_score) +
                 " sigmas); the model fails most at " + worst_regimes(r.after_analysis);
  }
  r.samples_used = std::move(samples);
  return r;
}

}  // namespace wtim::lab
