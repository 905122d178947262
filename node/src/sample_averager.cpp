#include "wtim/node/sample_averager.h"

#include <cmath>

namespace wtim::node {

namespace {
/// Timestamps that are multiples of the telemetry period in float are not
/// exact: a block closes a hair early rather than one sample late.
constexpr double kPeriodSlack = 1e-6;
}  // namespace

void SampleAverager::start(const estimator::FitSample& s) {
  n_ = 0;
  start_s_ = s.time_s;
  sum_ = estimator::FitSample{};
  channel_n_.fill(0);
  sigma_sq_sum_.fill(0.0);
  sigma_n_.fill(0);
}

bool SampleAverager::add(const estimator::FitSample& s, estimator::FitSample* out) {
  if (period_s_ <= 0.0) {
    *out = s;
    return true;
  }
  // Blocks are [start, start + period): the first sample beyond closes the
  // block before it and opens the next.
  const bool closes = n_ > 0 && s.time_s - start_s_ >= period_s_ * (1.0 - kPeriodSlack);
  if (closes) finish(out);
  if (n_ == 0 || closes) start(s);
  accumulate(s);
  return closes;
}

void SampleAverager::accumulate(const estimator::FitSample& s) {
  ++n_;
  sum_.time_s = s.time_s;  // the block's sample time is its newest
  sum_.slip += s.slip;
  sum_.slip_angle_rad += s.slip_angle_rad;
  sum_.load_N += s.load_N;
  sum_.omega_rad_s += s.omega_rad_s;
  sum_.has_omega = sum_.has_omega || s.has_omega;
  for (int c = 0; c < kNumChannels; ++c) {
    if (!s.has(c)) continue;
    const auto k = static_cast<std::size_t>(c);
    sum_.value[k] += s.value[k];
    ++channel_n_[k];
    if (s.has_sigma[k]) sigma_sq_sum_[k] += s.sigma[k] * s.sigma[k], ++sigma_n_[k];
  }
}

void SampleAverager::finish(estimator::FitSample* out) const {
  const double n = n_;
  estimator::FitSample m{};
  m.time_s = sum_.time_s;
  m.slip = sum_.slip / n;
  m.slip_angle_rad = sum_.slip_angle_rad / n;
  m.load_N = sum_.load_N / n;
  m.omega_rad_s = sum_.omega_rad_s / n;
  m.has_omega = sum_.has_omega;
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    if (channel_n_[k] == 0) continue;
    m.set(c, sum_.value[k] / channel_n_[k]);
    // The sigma of a mean of independent samples: sqrt(sum sigma^2) / n.
    if (sigma_n_[k] == channel_n_[k]) {
      m.sigma[k] = std::sqrt(sigma_sq_sum_[k]) / channel_n_[k];
      m.has_sigma[k] = true;
    }
  }
  *out = m;
}

}  // namespace wtim::node
