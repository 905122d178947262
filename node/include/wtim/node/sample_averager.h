// Block averages of one wheel's samples before they enter the estimator.
//
// The drives report at 100 Hz, but the soil is excited on the time scale of
// the slip changes (seconds).  Pushing every sample would fill the
// estimator's fixed window with half a second of nearly equal samples; the
// mean over 1 / sample_rate_hz keeps the window spanning the excitation, and
// divides the white noise of each channel by sqrt(n).
#pragma once

#include <array>
#include <cstdint>

#include "wtim/estimator/fit_sample.h"

namespace wtim::node {

class SampleAverager {
 public:
  /// `period_s` <= 0 passes every sample through.
  SampleAverager() = default;
  explicit SampleAverager(double period_s) : period_s_(period_s) {}
  /// Adds `s`; true (and `out` filled with the block before it) when `s`
  /// opens a new block.
  bool add(const estimator::FitSample& s, estimator::FitSample* out);
  void clear() { n_ = 0; }

 private:
  void start(const estimator::FitSample& s);
  void accumulate(const estimator::FitSample& s);
  void finish(estimator::FitSample* out) const;

  double period_s_ = 0.0;
  int n_ = 0;
  double start_s_ = 0.0;
  estimator::FitSample sum_{};
  std::array<int, kNumChannels> channel_n_{};
  std::array<double, kNumChannels> sigma_sq_sum_{};
  std::array<int, kNumChannels> sigma_n_{};
};

}  // namespace wtim::node
