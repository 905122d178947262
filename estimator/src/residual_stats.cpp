#include "wtim/estimator/residual_stats.h"

#include <algorithm>
#include <cmath>

#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/sample_cost.h"

namespace wtim::estimator {

namespace {
/// One sample's residuals, prediction - measurement by channel, into the
/// table, with their normalised form (raw / sigma, or whitened).
void add_sample(int index, const FitSample& s, const std::array<double, kNumChannels>& raw,
                const std::array<double, kNumChannels>& normalised, double equilibrium_error_N,
                const ResidualSettings& settings, ResidualTable* t) {
  t->max_equilibrium_error_N = std::max(t->max_equilibrium_error_N, equilibrium_error_N);
  // With a stated load sigma, F_z(h) - W is the load's error, a residual of
  // its own in chi2 (its degree of freedom is the latent sinkage's).
  if (s.input_sigma[static_cast<std::size_t>(Input::kLoad)] > 0.0) {
    const double r0 = equilibrium_error_N / equilibrium_sigma_N(s, settings);
    t->chi2 += r0 * r0;
  }
  for (int c = 0; c < kNumChannels; ++c) {
    if (!s.has(c)) continue;
    const auto k = static_cast<std::size_t>(c);
    t->raw[k].push_back(raw[k]);
    t->normalised[k].push_back(normalised[k]);
    t->sample[k].push_back(index);
    t->chi2 += normalised[k] * normalised[k];
    ++t->measurements;
  }
}

std::array<double, kNumChannels> normalise(const FitSample& s, const ResidualWhitening* w,
                                           const std::array<double, kNumChannels>& raw) {
  if (w != nullptr && w->active) return whiten(*w, raw);
  std::array<double, kNumChannels> out{};
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = s.has(static_cast<int>(k)) ? raw[k] / s.sigma[k] : 0.0;
  return out;
}

/// The memo holds the cost's residuals: r_0 = (F_z - W) / sigma_0, and
/// huber(normalised_c), which inverts exactly; raw = sigma_c normalised_c, or
/// L normalised when whitened.
void add_memoised(int index, const FitModel& m, const FitSample& s, const JacobianMemo& memo,
                  const ResidualWhitening* w, ResidualTable* t) {
  std::array<double, kNumChannels> normalised{}, raw{};
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    normalised[k] = s.has(c) ? huber_inverse(memo.residual[k + 1], m.residual.huber_threshold) : 0.0;
  }
  const bool whitened = w != nullptr && w->active;
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (!whitened) {
      raw[k] = normalised[k] * s.sigma[k];
      continue;
    }
    for (int j = 0; j <= c; ++j) raw[k] += w->chol(c, j) * normalised[static_cast<std::size_t>(j)];
  }
  add_sample(index, s, raw, normalised, std::abs(memo.residual[0]) * equilibrium_sigma_N(s, m.residual), m.residual, t);
}
}  // namespace

ResidualTable residual_table(const FitModel& m, const double* theta, const FitSample* samples, int n,
                             const double* sinkage_m, JacobianMemo* const* memo,
                             const ResidualWhitening* whitening) {
  ResidualTable t;
  const Params<double> p = m.with(theta);
  for (int i = 0; i < n; ++i) {
    const FitSample& s = samples[i];
    const ResidualWhitening* w = whitening != nullptr ? &whitening[i] : nullptr;
    if (memo != nullptr && memo[i]->matches(theta, m.free.size(), sinkage_m[i], s.sigma, w)) {
      add_memoised(i, m, s, *memo[i], w, &t);
      continue;
    }
    WheelOutput<double> out;
    if (!evaluate_at_sinkage(p, m.options, sinkage_m[i], s.slip, s.slip_angle_rad, &out).ok()) {
      ++t.failed;
      continue;
    }
    const std::array<double, kNumChannels> pred = predicted_channels(p, m.options, out, s);
    std::array<double, kNumChannels> raw{};
    for (int c = 0; c < kNumChannels; ++c) {
      const auto k = static_cast<std::size_t>(c);
      raw[k] = s.has(c) ? pred[k] - s.value[k] : 0.0;
    }
    add_sample(i, s, raw, normalise(s, w, raw), std::abs(out.wrench.force_N.z() - s.load_N), m.residual, &t);
  }
  return t;
}

std::array<ChannelReport, kNumChannels> channel_reports(const ResidualTable& res, const std::vector<FitSample>& samples,
                                                        const std::array<NoiseSource, kNumChannels>& source) {
  std::array<ChannelReport, kNumChannels> out{};
  for (std::size_t c = 0; c < out.size(); ++c) {
    ChannelReport& r = out[c];
    r.source = source[c];
    r.count = static_cast<int>(res.raw[c].size());
    if (r.count == 0) continue;
    double sq = 0.0, sqn = 0.0;
    for (std::size_t i = 0; i < res.raw[c].size(); ++i) {
      sq += res.raw[c][i] * res.raw[c][i];
      sqn += res.normalised[c][i] * res.normalised[c][i];
    }
    r.rms = std::sqrt(sq / r.count);
    r.rms_normalised = std::sqrt(sqn / r.count);
    std::vector<double> sigmas;
    for (const FitSample& s : samples) {
      if (s.has(static_cast<int>(c))) sigmas.push_back(s.sigma[c]);
    }
    std::nth_element(sigmas.begin(), sigmas.begin() + static_cast<std::ptrdiff_t>(sigmas.size() / 2), sigmas.end());
    r.sigma = sigmas[sigmas.size() / 2];
  }
  return out;
}

bool chi2_consistent(double chi2, int dof) {
  if (dof <= 0) return true;
  // Wilson-Hilferty: (chi2/dof)^(1/3) ~ N(1 - 2/(9 dof), 2/(9 dof)).
  const double v = 2.0 / (9.0 * dof);
  const double z = (std::cbrt(chi2 / dof) - (1.0 - v)) / std::sqrt(v);
  constexpr double kZ999 = 3.09;  // two-sided 99.8 %
  return std::abs(z) <= kZ999;
}

bool chi2_above_noise(double chi2, int dof) { return dof > 0 && chi2 > dof && !chi2_consistent(chi2, dof); }

}  // namespace wtim::estimator
