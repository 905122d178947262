// A one-sided CUSUM on the innovations of new samples: z is the mean of the
// squared normalised prediction errors of one sample, divided by the
// window's chi2/dof (E[z] = 1 when the estimate is right and the noise
// model right up to a constant factor).  S <- max(0, S + min(z, cap) - 1 -
// drift); an alarm when S > threshold.  The onset is the first sample after
// S last was 0.  The estimator keeps only the samples from the alarm on (see
// OnlineEstimator::restart_after_change), so that it re-converges on the new
// soil instead of averaging two.
#pragma once

#include <cstdint>

namespace wtim::estimator {

struct ChangeSettings {
  /// k: slack per sample, in units of E[z].  2, not the textbook 0.5: on the
  /// sim rover whole stretches of the sweep fit at z ~ 2-3 (block means, slip
  /// noise), S crept up to the threshold and one 6-sigma sample then raised a
  /// false alarm.  A new soil gives z at the cap, 25, and still alarms within
  /// two samples.
  double drift = 2.0;
  double threshold = 40.0;  ///< h: about two capped samples, so one outlier is no alarm
  double cap = 25.0;        ///< z is capped (5 sigma) so one wild sample moves S by a bounded step
  /// z is divided by the settled window's chi2/dof (at least 1), so that a
  /// noise model optimistic by a constant factor does not keep the detector
  /// in alarm.  Above this chi2/dof the misfit is systematic, not noise, and
  /// the detector does not run.
  double max_z_scale = 3.0;
};

class CusumDetector {
 public:
  explicit CusumDetector(const ChangeSettings& s = {}) : settings_(s) {}
  /// Feeds one sample's z; true on alarm.
  bool update(double z, std::uint64_t sequence);
  void reset();
  double statistic() const { return s_; }
  std::uint64_t onset() const { return onset_; }

 private:
  ChangeSettings settings_;
  double s_ = 0.0;
  std::uint64_t onset_ = 0;
};

}  // namespace wtim::estimator
