// A fixed-size histogram of latencies, for the fast path's exit summary
// (cyclictest-style percentiles) without allocating on the fast path: 40 log-spaced
// bins per decade from 1 us to 10 s, so a percentile is known to within
// 6 % of its value.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace wtim::node {

class LatencyHistogram {
 public:
  static constexpr int kBinsPerDecade = 40;
  static constexpr double kMin_s = 1e-6;
  static constexpr int kDecades = 7;
  static constexpr int kBins = kBinsPerDecade * kDecades + 2;  ///< below kMin_s, the decades, above

  void add(double latency_s) {
    ++count_;
    if (latency_s > max_s_) max_s_ = latency_s;
    int bin = 0;
    if (latency_s >= kMin_s) {
      bin = 1 + static_cast<int>(std::floor(std::log10(latency_s / kMin_s) * kBinsPerDecade));
      if (bin >= kBins) bin = kBins - 1;
    }
    ++bins_[static_cast<std::size_t>(bin)];
  }

  std::uint64_t count() const { return count_; }
  double max_s() const { return max_s_; }

  /// The upper edge of the bin holding the p-quantile (0 <= p <= 1), 0 when empty.
  double percentile_s(double p) const {
    if (count_ == 0) return 0.0;
    const double target = p * static_cast<double>(count_);
    std::uint64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += bins_[static_cast<std::size_t>(b)];
      if (static_cast<double>(seen) >= target && seen > 0) {
        return b == kBins - 1 ? max_s_ : kMin_s * std::pow(10.0, static_cast<double>(b) / kBinsPerDecade);
      }
    }
    return max_s_;
  }

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double max_s_ = 0.0;
};

}  // namespace wtim::node
