#include "wtim/estimator/change_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/chi_squared.hpp>

#include "wtim/estimator/noise_model.h"

namespace wtim::estimator {

namespace {
/// A scale, in units of the stated sigma, where no resolution is given.
constexpr double kMinScale = 1e-9;
constexpr double kSecondsPerHour = 3600.0;
/// The exceedance count and the score test share the false-alarm rate.
constexpr int kTests = 2;

int channel_count(const NormalisedResidual& s) {
  int n = 0;
  for (int c = 0; c < kNumChannels; ++c) n += s.has(c) ? 1 : 0;
  return n;
}

double log_beta(double a, double b) { return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b); }

/// P(X >= x) where X, the count of m new samples above the (1 - p0)
/// quantile of n reference samples, is Beta-Binomial(m, n p0 + 1, n (1 - p0)):
/// the exceedance probability of an empirical quantile is itself
/// Beta-distributed, and this is the count's predictive distribution, exact
/// for independent samples.  Real m and n are effective sizes (m / f, n / f):
/// the sum runs over the integers from ceil(x) to floor(m).
double exceedance_tail(double x, double m, double n, double p0) {
  const double a = n * p0 + 1.0, b = n * (1.0 - p0);
  const double log_norm = std::lgamma(m + 1.0) - log_beta(a, b);
  double tail = 0.0;
  for (double k = std::ceil(x); k <= std::floor(m); k += 1.0) {
    tail += std::exp(log_norm - std::lgamma(k + 1.0) - std::lgamma(m - k + 1.0) + log_beta(k + a, m - k + b));
  }
  return tail;
}

double quantile(std::vector<double>* v, int n, double q) {
  const auto k = static_cast<std::ptrdiff_t>(std::min<double>(n - 1, std::floor(q * n)));
  std::nth_element(v->begin(), v->begin() + k, v->begin() + n);
  return (*v)[static_cast<std::size_t>(k)];
}
}  // namespace

bool ChangeDetector::allocate(const ChangeSettings& s, int reference_capacity, std::string* error) {
  const auto fail = [&](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(s.false_alarms_per_hour > 0.0 && std::isfinite(s.false_alarms_per_hour)))
    return fail("online.change_false_alarms_per_hour must be a finite number > 0, not " +
                std::to_string(s.false_alarms_per_hour));
  if (!(s.exceed_probability > 0.0 && s.exceed_probability < 0.5))
    return fail("online.change_exceed_probability must be in (0, 0.5), not " + std::to_string(s.exceed_probability));
  int longest = 0;
  for (int m : s.test_lengths) {
    if (m < 0 || m == 1) return fail("online.change_test_lengths must be 0 (unused) or >= 2, not " + std::to_string(m));
    longest = std::max(longest, m);
  }
  if (longest == 0) return fail("online.change_test_lengths: at least one length must be used");
  if (s.min_reference < 2) return fail("the change detector's reference needs at least 2 samples");
  if (s.reference_lag < 0) return fail("the change detector's reference lag must be >= 0");
  settings_ = s;
  const auto cap = static_cast<std::size_t>(std::max(reference_capacity, 1));
  work_.assign(cap, 0.0);
  ref_d_.assign(cap, 0.0);
  ref_ind_.assign(cap, 0.0);
  // The tests' samples, and older ones for the innovations' long-run factor.
  exceeded_.assign(static_cast<std::size_t>(longest) + cap, 0);
  sequence_.assign(static_cast<std::size_t>(longest) + cap, 0);
  scores_.assign(static_cast<std::size_t>(longest) + cap, SampleScore{});
  history_.assign(cap * kMaxFreeParams, 0.0);
  references_.assign(static_cast<std::size_t>(s.reference_lag + 1), Reference{});
  tested_ = exceedances_ = count_alarms_ = score_alarms_ = 0;
  reset();
  return true;
}

void ChangeDetector::reset() {
  std::fill(references_.begin(), references_.end(), Reference{});
  newest_ = -1;
  references_set_ = 0;
  head_ = size_ = 0;
  statistic_ = 0.0;
  onset_ = 0;
}

const ChangeDetector::Reference& ChangeDetector::active() const {
  static const Reference kNone{};
  if (newest_ < 0) return kNone;
  // The one set reference_lag ago, or the oldest there is.
  const int depth = static_cast<int>(references_.size());
  const int back = std::min(references_set_ - 1, depth - 1);
  return references_[static_cast<std::size_t>((newest_ - back + depth) % depth)];
}

void ChangeDetector::measure_scales(const NormalisedResidual* samples, int n,
                                    const std::array<double, kNumChannels>& resolution, Reference* ref) {
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    int m = 0;
    for (int i = 0; i < n; ++i) {
      if (samples[i].has(c)) work_[static_cast<std::size_t>(m++)] = samples[i].r[k];
    }
    if (m == 0) {
      ref->scale[k] = 1.0;
      continue;
    }
    const double median = quantile(&work_, m, 0.5);
    for (int i = 0; i < m; ++i) work_[static_cast<std::size_t>(i)] = std::abs(work_[static_cast<std::size_t>(i)] - median);
    // Never below the channel's resolution: noise-free telemetry fits to
    // 1e-6 N m, far below the estimator's sigma floor, and every step of the
    // tracking estimate moved such innovations by many of their own scales
    // (7 false alarms in 30 s of the noise-free sim).
    const double floor = resolution[k] > 0.0 ? resolution[k] : kMinScale;
    ref->scale[k] = std::max(kMadToSigma * quantile(&work_, m, 0.5), floor);
  }
}

namespace {
double distance_with(const std::array<double, kNumChannels>& scale, const NormalisedResidual& s) {
  double sum = 0.0;
  int count = 0;
  for (int c = 0; c < kNumChannels; ++c) {
    if (!s.has(c)) continue;
    const double u = s.r[static_cast<std::size_t>(c)] / scale[static_cast<std::size_t>(c)];
    sum += u * u;
    ++count;
  }
  if (count == 0 || !std::isfinite(sum)) return std::numeric_limits<double>::infinity();
  return std::sqrt(sum / count);
}
}  // namespace

double ChangeDetector::distance(const NormalisedResidual& s) const { return distance_with(active().scale, s); }

bool ChangeDetector::outlier(const NormalisedResidual& s) const {
  const Reference& ref = active();
  for (int c = 0; c < kNumChannels; ++c) {
    if (!s.has(c)) continue;
    const double u = s.r[static_cast<std::size_t>(c)] / ref.scale[static_cast<std::size_t>(c)];
    if (!(std::abs(u) <= settings_.outlier_scales)) return true;
  }
  return false;
}

void ChangeDetector::measure_long_run(const double* centred, int n, std::array<double, 3>* f_out) const {
  // Bartlett-weighted autocorrelation of centred exceedance indicators:
  // Var(sum of m) = m gamma_0 f_m.  Lags up to n / 3, where the estimates of
  // rho_k still rest on enough pairs.
  double gamma0 = 0.0;
  for (int i = 0; i < n; ++i) gamma0 += centred[i] * centred[i];
  for (std::size_t j = 0; j < settings_.test_lengths.size(); ++j) {
    const int m = settings_.test_lengths[j];
    double f = 1.0;
    if (m > 0 && gamma0 > 0.0) {
      const int max_lag = std::min(m - 1, n / 3);
      for (int k = 1; k <= max_lag; ++k) {
        double gamma = 0.0;
        for (int i = 0; i + k < n; ++i) gamma += centred[i] * centred[i + k];
        f += 2.0 * (1.0 - static_cast<double>(k) / m) * gamma / gamma0;
      }
    }
    (*f_out)[j] = std::clamp(f, 1.0, static_cast<double>(std::max(m, 1)));
  }
}

void ChangeDetector::innovations_long_run(std::array<double, 3>* f_out) {
  // The tested samples older than the longest test, oldest first.  In-sample
  // residuals understate how long errors stay correlated: the fit absorbs
  // their slow part, the next samples' innovations keep it (AR(1) slip
  // error, rho 0.9: the exceedance share stayed at 0.10, but the alarms came
  // at 28 times the stated rate).
  const int longest = *std::max_element(settings_.test_lengths.begin(), settings_.test_lengths.end());
  const int n = std::min(size_ - longest, static_cast<int>(ref_ind_.size()));
  if (n < settings_.min_reference) return;
  double share = 0.0;
  for (int i = 0; i < n; ++i) {
    const std::size_t at = ring_at(size_ - i);
    ref_ind_[static_cast<std::size_t>(i)] = exceeded_[at];
    share += exceeded_[at];
  }
  share /= n;
  for (int i = 0; i < n; ++i) ref_ind_[static_cast<std::size_t>(i)] -= share;
  std::array<double, 3> f{};
  measure_long_run(ref_ind_.data(), n, &f);
  for (std::size_t j = 0; j < f.size(); ++j) (*f_out)[j] = std::max((*f_out)[j], f[j]);
}

void ChangeDetector::measure_thresholds(int n, Reference* ref) const {
  ref->ready = false;
  for (std::size_t j = 0; j < settings_.test_lengths.size(); ++j) {
    const int m = settings_.test_lengths[j];
    const double f = ref->long_run[j];
    int lo = 1, hi = m + 1;  // the smallest count N in [1, m] with tail <= alpha; m + 1: none
    while (lo < hi) {
      const int mid = (lo + hi) / 2;
      if (exceedance_tail(mid / f, m / f, n / f, ref->p0) <= alpha_) {
        hi = mid;
      } else {
        lo = mid + 1;
      }
    }
    ref->needed[j] = m > 0 ? lo : 0;
    ref->ready = ref->ready || (m > 0 && lo <= m);
  }
}

void ChangeDetector::set_reference(const NormalisedResidual* samples, int n, int free_count, double sample_period_s,
                                   const std::array<double, kNumChannels>& resolution) {
  const int depth = static_cast<int>(references_.size());
  newest_ = (newest_ + 1) % depth;
  references_set_ = std::min(references_set_ + 1, depth);
  Reference& ref = references_[static_cast<std::size_t>(newest_)];
  ref = Reference{};
  n = std::min(n, static_cast<int>(ref_d_.size()));
  if (n < settings_.min_reference || n <= free_count || !(sample_period_s > 0.0)) return;
  measure_scales(samples, n, resolution, &ref);
  for (int i = 0; i < n; ++i) ref_d_[static_cast<std::size_t>(i)] = distance_with(ref.scale, samples[i]);
  std::copy(ref_d_.begin(), ref_d_.begin() + n, work_.begin());
  const double tau_in_sample = quantile(&work_, n, 1.0 - settings_.exceed_probability);
  double share = 0.0;
  for (int i = 0; i < n; ++i) share += ref_d_[static_cast<std::size_t>(i)] > tau_in_sample ? 1.0 : 0.0;
  share /= n;
  for (int i = 0; i < n; ++i)
    ref_ind_[static_cast<std::size_t>(i)] = (ref_d_[static_cast<std::size_t>(i)] > tau_in_sample ? 1.0 : 0.0) - share;
  measure_long_run(ref_ind_.data(), n, &ref.long_run);
  innovations_long_run(&ref.long_run);
  // In-sample residuals are smaller than a new sample's innovation: by
  // (n - k) / n in variance for the fit, and the estimate's own error adds
  // about k / n.  Scale tau so that p0 holds for new samples.
  // And never below tau under Gaussian noise of the scales themselves: the
  // (1 - p0) quantile of sqrt(chi2_C / C) for the reference's C channels.
  // Where the resolution floors the scales, the residuals under it are
  // quantisation, not a distribution to take a quantile of.
  int channels = 0;
  for (int i = 0; i < n; ++i) channels = std::max(channels, channel_count(samples[i]));
  const double nominal = std::sqrt(
      boost::math::quantile(boost::math::chi_squared(std::max(channels, 1)), 1.0 - settings_.exceed_probability) /
      std::max(channels, 1));
  ref.tau = std::max(tau_in_sample * std::sqrt(static_cast<double>(n + free_count) / (n - free_count)), nominal);
  ref.p0 = share;
  const int lengths = static_cast<int>(std::count_if(settings_.test_lengths.begin(), settings_.test_lengths.end(),
                                                     [](int m) { return m > 0; }));
  alpha_ = settings_.false_alarms_per_hour * sample_period_s / kSecondsPerHour / lengths / kTests;
  measure_thresholds(n, &ref);
}

void ChangeDetector::set_reference_scores(const ScoreWindow& window) {
  if (newest_ < 0) return;
  Reference& ref = references_[static_cast<std::size_t>(newest_)];
  ref.score = ScoreReference{};
  if (!ref.ready) return;
  // The tested samples older than the longest test, oldest first, as for
  // the exceedances' long-run factor (innovations_long_run).
  const int k = window.free_count;
  const int longest = *std::max_element(settings_.test_lengths.begin(), settings_.test_lengths.end());
  const int older = std::min(size_ - longest, static_cast<int>(history_.size()) / kMaxFreeParams);
  ScoreHistory history;
  history.scores = history_.data();
  for (int i = 0; i < older; ++i) {
    const SampleScore& s = scores_[ring_at(size_ - i)];
    if (s.score.head(k).isZero(0.0)) continue;  // no score: the sample could not be evaluated
    std::copy(s.score.data(), s.score.data() + k, history_.begin() + static_cast<std::ptrdiff_t>(history.n) * k);
    history.information_sum += s.information;
    history.output_information_sum += s.output_information;
    ++history.n;
  }
  ref.score = measure_score_reference(window, history, alpha_);
}

std::size_t ChangeDetector::ring_at(int back) const {
  const int cap = static_cast<int>(exceeded_.size());
  return static_cast<std::size_t>((head_ - back + 2 * cap) % cap);
}

int ChangeDetector::count_last(int m) const {
  int count = 0;
  for (int i = 1; i <= m; ++i) count += exceeded_[ring_at(i)];
  return count;
}

int ChangeDetector::count_alarm_length() {
  const Reference& ref = active();
  int alarm_length = 0;
  for (std::size_t j = 0; j < settings_.test_lengths.size(); ++j) {
    const int m = settings_.test_lengths[j];
    if (m <= 0 || m > size_ || ref.needed[j] > m) continue;
    const double ratio = static_cast<double>(count_last(m)) / ref.needed[j];
    statistic_ = std::max(statistic_, ratio);
    if (ratio >= 1.0 && alarm_length == 0) alarm_length = m;
  }
  return alarm_length;
}

int ChangeDetector::score_alarm_length() {
  const Reference& ref = active();
  if (!ref.score.ready) return 0;
  // One pass back over the ring, the test of each length taken as the sums
  // reach it; the alarm is the first alarming length in the settings' order.
  constexpr std::size_t kLengths = std::tuple_size<decltype(settings_.test_lengths)>::value;
  std::array<double, kLengths> ratio{};
  std::array<int, kLengths> order{};
  for (std::size_t j = 0; j < kLengths; ++j) order[j] = static_cast<int>(j);
  std::sort(order.begin(), order.end(),
            [this](int a, int b) { return settings_.test_lengths[static_cast<std::size_t>(a)] < settings_.test_lengths[static_cast<std::size_t>(b)]; });
  ScoreVector g = ScoreVector::Zero();
  ScoreMatrix h = ScoreMatrix::Zero(), h_out = ScoreMatrix::Zero();
  int summed = 0;
  for (int j : order) {
    const int m = settings_.test_lengths[static_cast<std::size_t>(j)];
    if (m <= 0 || m > size_) continue;
    for (; summed < m; ++summed) {
      const SampleScore& s = scores_[ring_at(summed + 1)];
      g += s.score;
      h += s.information;
      h_out += s.output_information;
    }
    ratio[static_cast<std::size_t>(j)] = score_statistic(ref.score, g, h, h_out).ratio;
    statistic_ = std::max(statistic_, ratio[static_cast<std::size_t>(j)]);
  }
  for (std::size_t j = 0; j < kLengths; ++j)
    if (ratio[j] >= 1.0) return settings_.test_lengths[j];
  return 0;
}

bool ChangeDetector::update(double d, const SampleScore* score, std::uint64_t sequence) {
  const Reference& ref = active();
  if (!ref.ready) return false;
  const int cap = static_cast<int>(exceeded_.size());
  exceeded_[static_cast<std::size_t>(head_)] = !(d <= ref.tau) ? 1 : 0;  // NaN and infinity exceed
  ++tested_;
  exceedances_ += exceeded_[static_cast<std::size_t>(head_)];
  sequence_[static_cast<std::size_t>(head_)] = sequence;
  const bool usable = score != nullptr && score->score.allFinite() && score->information.allFinite() &&
                      score->output_information.allFinite();
  SampleScore& slot = scores_[static_cast<std::size_t>(head_)];
  slot = usable ? *score : SampleScore{};
  if (usable && slot.output_information.isZero(0.0)) slot.output_information = slot.information;  // no split: all output
  head_ = (head_ + 1) % cap;
  size_ = std::min(size_ + 1, cap);
  statistic_ = 0.0;
  const int by_count = count_alarm_length();
  const int by_score = score_alarm_length();
  if (by_count > 0) {
    ++count_alarms_;
    onset_ = change_point(by_count);
    return true;
  }
  if (by_score == 0) return false;
  ++score_alarms_;
  onset_ = score_change_point(by_score);
  return true;
}

std::uint64_t ChangeDetector::score_change_point(int length) const {
  // The split of the alarming window whose later part has the largest score
  // statistic relative to its threshold: where the scores began to drift.
  const ScoreReference& ref = active().score;
  ScoreVector g = ScoreVector::Zero();
  ScoreMatrix h = ScoreMatrix::Zero(), h_out = ScoreMatrix::Zero();
  double best = -1.0;
  int best_back = 1;
  for (int back = 1; back <= length; ++back) {  // [back, 1] are the samples after the split
    const SampleScore& s = scores_[ring_at(back)];
    g += s.score;
    h += s.information;
    h_out += s.output_information;
    const double ratio = score_statistic(ref, g, h, h_out).ratio;
    if (ratio > best) {
      best = ratio;
      best_back = back;
    }
  }
  return sequence_[ring_at(best_back)];
}

std::uint64_t ChangeDetector::change_point(int length) const {
  // The split of the alarming window that maximises the binomial
  // log-likelihood ratio of "exceedance rate a / L after it" against p0
  // (the change-point estimate of Page and Hinkley), moved to the first
  // exceeding sample after it.
  const double p0 = active().p0;
  const auto at = [&](int i) { return ring_at(length - i); };  // i = 0: the oldest sample of the window
  double best = -1.0;
  int best_start = length - 1, after = 0;
  for (int start = length - 1; start >= 0; --start) {  // after = exceedances in [start, length)
    after += exceeded_[at(start)];
    const double span = length - start, rate = after / span;
    if (rate <= p0) continue;
    const double llr =
        after * std::log(rate / p0) + (rate < 1.0 ? (span - after) * std::log((1.0 - rate) / (1.0 - p0)) : 0.0);
    if (llr > best) {
      best = llr;
      best_start = start;
    }
  }
  while (best_start < length - 1 && exceeded_[at(best_start)] == 0) ++best_start;
  return sequence_[at(best_start)];
}

}  // namespace wtim::estimator
