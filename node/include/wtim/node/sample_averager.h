// Block means of one wheel's samples before they enter the estimator.
//
// The drives report at 100 Hz, but the soil is excited on the time scale of
// the slip changes (seconds).  Pushing every sample would fill the
// estimator's fixed window with half a second of nearly equal samples; the
// mean over 1 / sample_rate_hz keeps the window spanning the excitation, and
// divides the white noise of each channel by sqrt(n).  The block mean is
// also what WTIM_WHEEL_STATE reports, so that subscribers see the samples the
// estimator used, at a rate LCM loggers keep up with.
#pragma once

#include <array>

#include "wtim/node/sample_builder.h"

namespace wtim::node {

class SampleAverager {
 public:
  SampleAverager() = default;
  /// `period_s` <= 0 passes every sample through.
  explicit SampleAverager(double period_s) : period_s_(period_s) {}
  /// Adds `s`; true (and `out` filled with the block before it) when `s`
  /// opens a new block.  Blocks are [start, start + period).
  bool add(const WheelSample& s, WheelSample* out);
  void clear() { n_ = 0; }

 private:
  void start(const WheelSample& s);
  void accumulate(const WheelSample& s);
  void finish(WheelSample* out) const;

  double period_s_ = 0.0;
  int n_ = 0;
  double start_s_ = 0.0;
  WheelSample sum_{};
  std::array<int, kNumChannels> channel_n_{};
  std::array<double, kNumChannels> sigma_sq_sum_{};
  std::array<int, kNumChannels> sigma_n_{};
  double last_speed_message_s_ = -1e300;
  double last_load_message_s_ = -1e300;
};

}  // namespace wtim::node
