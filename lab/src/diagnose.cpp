#include "wtim/lab/diagnose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include "wtim/estimator/prior.h"

namespace wtim::lab {

using estimator::FitSample;
using estimator::FreeParameters;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

/// Fits on the full data (for AIC/BIC and the reported parameters; skipped
/// when `full_fit` already holds that fit from `start`) and on each training
/// split (for the held-out error).
ModelScore score(const std::string& name, const ModelConfig& start, const FreeParameters& free,
                 const std::vector<FitSample>& samples, const std::vector<int>& fold, const DiagnoseSettings& st,
                 const std::optional<Params<double>>& full_fit = std::nullopt) {
  const auto t0 = std::chrono::steady_clock::now();
  ModelScore s;
  s.effect = name;
  s.free = free.ids();
  s.model = start;
  const estimator::NoiseConfig fixed_noise{};  // every sample carries its sigma here
  try {
    if (full_fit) {
      s.model.params = *full_fit;
    } else {
      if (st.progress) st.progress("fitting " + name + " on all " + std::to_string(samples.size()) + " samples");
      s.model.params = fit(start, free, fixed_noise, samples, st).params;
    }
    const std::vector<SampleEvaluation> full = evaluate_samples(s.model, samples);
    const double rms = normalised_rms(samples, full, &s.measurements);
    s.chi2 = rms * rms * s.measurements;
    const double k = free.size();
    s.aic = s.chi2 + 2.0 * k;
    s.bic = s.chi2 + k * std::log(std::max(1, s.measurements));

    std::array<double, kNumChannels> sq{};
    std::array<int, kNumChannels> cnt{};
    double sqz = 0.0;
    int nz = 0;
    for (int f = 0; f < st.folds; ++f) {
      std::vector<FitSample> train, test;
      for (std::size_t i = 0; i < samples.size(); ++i) (fold[i] == f ? test : train).push_back(samples[i]);
      if (test.empty()) continue;
      if (st.progress) {
        st.progress("fitting " + name + ", fold " + std::to_string(f + 1) + "/" + std::to_string(st.folds));
      }
      ModelConfig m = start;
      m.params = fit(start, free, fixed_noise, train, st).params;
      const std::vector<SampleEvaluation> e = evaluate_samples(m, test);
      for (std::size_t i = 0; i < test.size(); ++i) {
        if (!e[i].ok()) {
          ++s.cv_failed;
          continue;
        }
        for (int c = 0; c < kNumChannels; ++c) {
          if (!test[i].has(c)) continue;
          const auto kc = static_cast<std::size_t>(c);
          sq[kc] += e[i].residual[kc] * e[i].residual[kc];
          ++cnt[kc];
          const double z = e[i].residual[kc] / test[i].sigma[kc];
          sqz += z * z;
          ++nz;
        }
      }
    }
    for (std::size_t c = 0; c < kNumChannels; ++c) s.cv_rms[c] = cnt[c] > 0 ? std::sqrt(sq[c] / cnt[c]) : 0.0;
    s.cv_score = nz > 0 ? std::sqrt(sqz / nz) : 0.0;
    s.ok = nz > 0;
    if (!s.ok) s.error = "no held-out sample could be evaluated";
  } catch (const std::exception& e) {
    s.ok = false;
    s.error = e.what();
  }
  s.seconds = seconds_since(t0);
  return s;
}

struct BestStart {
  ModelConfig start;
  std::optional<Params<double>> full_fit;  ///< the full-data fit from `start`, when one was made
};

/// Several basins: of the effect's start points, the one whose full-data fit
/// has the lowest chi2, with that fit (so that score() need not repeat it).
BestStart best_start(const LabEffect& e, const ModelConfig& start, const FreeParameters& free,
                     const std::vector<FitSample>& samples, const DiagnoseSettings& settings) {
  BestStart best{start, std::nullopt};
  double best_chi2 = 1e300;
  for (std::size_t a = 0; a < e.alternative_starts.size() + 1 && !e.alternative_starts.empty(); ++a) {
    ModelConfig trial = start;
    if (a > 0) e.alternative_starts[a - 1](&trial);
    try {
      if (settings.progress) settings.progress("start " + std::to_string(a + 1) + " of " + e.name);
      ModelConfig fitted = trial;
      fitted.params = fit(trial, free, {}, samples, settings).params;
      int n = 0;
      const double z = normalised_rms(samples, evaluate_samples(fitted, samples), &n);
      if (std::isfinite(z) && z * z * n < best_chi2) {
        best_chi2 = z * z * n;
        best = {trial, fitted.params};
      }
    } catch (const std::exception&) {
      // a start the fit cannot use: try the next
    }
  }
  return best;
}

std::string fmt(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

}  // namespace

DiagnoseResult diagnose(const ModelConfig& model, const estimator::NoiseConfig& noise, std::vector<FitSample> samples,
                        const DiagnoseSettings& settings) {
  if (settings.folds < 2) throw std::invalid_argument("diagnose: folds must be >= 2");
  DiagnoseResult r;
  r.samples = static_cast<int>(samples.size());
  const FreeParameters base_free = FreeParameters::parse(settings.free_list);

  // 1. The baseline, as `wtim fit` fits it; its noise sigmas (per sample,
  // [noise], or robust from its residuals) then weight every other fit.
  if (settings.progress) settings.progress("fitting the baseline");
  const estimator::FitResult base = fit(model, base_free, noise, samples, settings);
  for (int c = 0; c < kNumChannels; ++c) {
    const double sigma = base.channels[static_cast<std::size_t>(c)].sigma;
    if (sigma > 0.0) estimator::assign_sigma(c, sigma, &samples);
  }
  for (FitSample& s : samples) {
    for (int c = 0; c < kNumChannels; ++c) {
      if (!s.has(c)) continue;
      const auto k = static_cast<std::size_t>(c);
      if (!(s.sigma[k] > 0.0)) s.present = static_cast<std::uint8_t>(s.present & ~(1u << c));  // no scale: drop
      s.has_sigma[k] = true;
    }
  }

  std::vector<int> fold(samples.size());
  std::vector<std::size_t> perm(samples.size());
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  std::mt19937 rng(settings.seed);
  std::shuffle(perm.begin(), perm.end(), rng);
  for (std::size_t i = 0; i < perm.size(); ++i)
    fold[perm[i]] = static_cast<int>(i % static_cast<std::size_t>(settings.folds));

  ModelConfig base_start = model;
  r.baseline = score("baseline", base_start, base_free, samples, fold, settings);
  if (!r.baseline.ok) throw estimator::FitError("diagnose: the baseline cannot be scored: " + r.baseline.error);
  r.baseline_eval = evaluate_samples(r.baseline.model, samples);
  r.baseline_analysis = analyse_residuals(samples, r.baseline_eval, model.params.radius_m());

  // 2. Every candidate not in the config, from the baseline's solution.
  for (const LabEffect& e : effect_catalogue()) {
    if (e.is_enabled(model)) continue;
    if (!settings.candidates.empty() &&
        std::find(settings.candidates.begin(), settings.candidates.end(), e.name) == settings.candidates.end()) {
      continue;
    }
    ModelConfig start = r.baseline.model;
    e.enable(&start);
    FreeParameters free;
    try {
      free = candidate_free(base_free, e);
    } catch (const std::exception& ex) {
      ModelScore s;
      s.effect = e.name;
      s.error = ex.what();
      r.candidates.push_back(s);
      continue;
    }
    const BestStart best = best_start(e, start, free, samples, settings);
    r.candidates.push_back(score(e.name, best.start, free, samples, fold, settings, best.full_fit));
  }
  std::stable_sort(r.candidates.begin(), r.candidates.end(), [](const ModelScore& a, const ModelScore& b) {
    if (a.ok != b.ok) return a.ok;
    return a.cv_score < b.cv_score;
  });

  // 3. Recommend the best only if it beats the baseline beyond noise.
  r.verdict = "no candidate explains the residual";
  if (!r.candidates.empty() && r.candidates.front().ok) {
    const ModelScore& best = r.candidates.front();
    const double gain = 1.0 - best.cv_score / r.baseline.cv_score;
    const double bic_drop = r.baseline.bic - best.bic;
    if (gain >= settings.min_cv_improvement && bic_drop >= settings.min_bic_drop) {
      r.recommended = 0;
      r.verdict = best.effect + ": held-out normalised RMS " + fmt(r.baseline.cv_score) + " -> " + fmt(best.cv_score) +
                  " (" + fmt(100.0 * gain) + " % lower), BIC lower by " + fmt(bic_drop);
    } else {
      r.verdict += " (best: " + best.effect + ", held-out normalised RMS " + fmt(r.baseline.cv_score) + " -> " +
                   fmt(best.cv_score) + ", BIC change " + fmt(-bic_drop) + ")";
    }
  }
  // 4. After: the recommended model's full-data fit.
  const ModelConfig& after = r.recommended >= 0 ? r.candidates.front().model : r.baseline.model;
  r.after_eval = evaluate_samples(after, samples);
  r.after_analysis = analyse_residuals(samples, r.after_eval, model.params.radius_m());
  r.samples_used = std::move(samples);
  return r;
}

}  // namespace wtim::lab
