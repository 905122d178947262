// Change detection with a stated false-alarm rate: a windowed exceedance
// test on the innovations of new samples, scale-free and distribution-free.
//
// A reference is the window of one solve: its in-sample residuals,
// normalised by their stated sigma, give each channel a robust scale s_c
// (1.4826 MAD, never below the channel's resolution) and each sample a
// distance d = sqrt(mean_c (r_c / s_c)^2).
// tau is the (1 - p0) quantile of the reference's d.  On an unchanged soil a
// new sample's innovation exceeds tau with probability about p0, whatever the
// noise's true scale, shape or the model's systematic misfit, because tau
// was measured on the same kind of samples: a sigma stated at half or twice
// the truth changes s_c, not the test.  Over the last m new samples the
// count of exceedances is then Beta-Binomial (the quantile of n samples is
// itself uncertain) when samples are independent; consecutive samples that
// share errors (block means, a drifting ground speed, a misfit that follows
// the slip sweep) inflate its variance by the long-run factor f_m of the
// reference's own exceedance sequence, or of the older innovations' where
// that is larger (Bartlett weights), and the count is
// tested in units of f_m, with effective sizes m / f_m and n / f_m.  The
// count needed to alarm at length m is the smallest whose tail probability is
// below alpha = (false alarms per hour) x (sample period) / 3600 / (number of
// lengths) / 2: a union bound over every test, so the stated rate is an
// upper bound.  One glitch adds at most one to a count.
//
// The second test, over the same lengths, is the score test of
// score_test.h: the new samples' parameter scores at the reference's
// estimate.  It is the more powerful one against a step of the soil (a
// shift of about 1 sigma per innovation at the accuracy bounds, which an
// exceedance count of 100 samples mostly missed); the count is kept for what
// moves the innovations away from every parameter direction.  Each test gets
// half of alpha.
//
// The reference in use lags the tests: it is the one set `reference_lag`
// solves ago, whose window held none of the samples of the longest test.
// The latest window has absorbed part of a change already (its scale grows
// as the new soil's samples enter it), which took away the power to see a
// small change.
//
// Everything is sized in allocate(); set_reference() and update() do not
// allocate, set_reference_scores() does (once per solve).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "wtim/channels.h"
#include "wtim/estimator/score_test.h"

namespace wtim::estimator {

struct ChangeSettings {
  /// The design rate: alarms per hour of driving on an unchanged soil.
  double false_alarms_per_hour = 0.05;
  /// p0: the reference quantile's tail.  Small enough that a handful of
  /// exceeding samples is already unusual, large enough that its quantile is
  /// well estimated from a window of 50-200 samples.
  double exceed_probability = 0.1;
  /// Test lengths m in samples: short for an abrupt change, long for a
  /// small one.  0 = unused.
  std::array<int, 3> test_lengths{10, 30, 100};
  /// The reference must hold this many samples (the estimator passes its
  /// min_samples_after_change); below it the detector does not run.
  int min_reference = 50;
  /// A new sample this many robust scales off in any channel is an outlier
  /// (not solved; it still counts as one exceedance).
  double outlier_scales = 8.0;
  /// References set since the one in use (the estimator passes the longest
  /// test length over its solve rate).
  int reference_lag = 10;
};

/// One sample's normalised residuals (prediction - measurement) / sigma, by
/// channel; `present` has bit c set for a measured channel.
struct NormalisedResidual {
  std::array<double, kNumChannels> r{};
  std::uint8_t present = 0;
  bool has(int c) const { return (present >> c) & 1u; }
};

/// A new sample's score and information at the reference's estimate
/// (window_solver.h, sample_score), in SI units, and the information's
/// output-noise part (score_test.h; all zero: all of it).
struct SampleScore {
  ScoreVector score = ScoreVector::Zero();
  ScoreMatrix information = ScoreMatrix::Zero();
  ScoreMatrix output_information = ScoreMatrix::Zero();
};

class ChangeDetector {
 public:
  /// Scratch for references of up to `reference_capacity` samples.  False
  /// (with the reason in *error) for settings that cannot work.
  bool allocate(const ChangeSettings& s, int reference_capacity, std::string* error);

  /// The reference from the last solve's window (time order), its free
  /// parameter count, its sample period, and each channel's resolution in
  /// units of its sigma: scales never go below it (NaN or <= 0: none).
  void set_reference(const NormalisedResidual* samples, int n, int free_count, double sample_period_s,
                     const std::array<double, kNumChannels>& resolution = {});
  /// The score test's part of the reference set last (score_test.h): the
  /// window's in-sample scores, information, covariance and estimate.
  void set_reference_scores(const ScoreWindow& window);
  /// Whether the score test can run, and the estimate at which new samples'
  /// scores are to be taken.
  bool score_ready() const { return active().score.ready; }
  const std::array<double, kMaxFreeParams>& score_theta() const { return active().score.theta; }
  /// The score test's reference in use (its noise factors, for tests and traces).
  const ScoreReference& score_reference() const { return active().score; }
  /// Whether the detector can run: a reference of at least min_reference
  /// samples, and at least one test length that can alarm at all.
  bool ready() const { return active().ready; }

  /// d of a new sample against the reference (infinite when it has no channel).
  double distance(const NormalisedResidual& s) const;
  /// Whether any channel of `s` is beyond outlier_scales robust scales.
  bool outlier(const NormalisedResidual& s) const;
  /// Feeds one new sample's distance (as pushed, increasing sequence).
  /// True on alarm; onset() is then the change point within the alarming
  /// window.
  /// `score` (may be null: no score test for this sample) joins the score test.
  bool update(double distance, const SampleScore* score, std::uint64_t sequence);
  bool update(double distance, std::uint64_t sequence) { return update(distance, nullptr, sequence); }
  /// Forgets the reference and the tested samples.
  void reset();

  std::uint64_t onset() const { return onset_; }
  /// Largest count / needed count over the lengths now (>= 1 alarms), for
  /// traces and health.
  double statistic() const { return statistic_; }
  /// The count needed to alarm over the last `test_lengths[i]` samples
  /// (> length: that length cannot alarm), and its long-run factor.
  int needed(int i) const { return active().needed[static_cast<std::size_t>(i)]; }
  double long_run_factor(int i) const { return active().long_run[static_cast<std::size_t>(i)]; }
  double threshold() const { return active().tau; }
  /// Samples tested and how many exceeded tau, since allocate(): on an
  /// unchanged soil their ratio should be about p0 (exceed_probability).
  std::uint64_t tested() const { return tested_; }
  std::uint64_t exceedances() const { return exceedances_; }
  /// Alarms since allocate() by the test that raised them.
  std::uint64_t count_alarms() const { return count_alarms_; }
  std::uint64_t score_alarms() const { return score_alarms_; }
  double alpha() const { return alpha_; }

 private:
  struct Reference {
    bool ready = false;
    std::array<double, kNumChannels> scale{};
    double tau = 0.0;
    double p0 = 0.0;
    std::array<int, 3> needed{};
    std::array<double, 3> long_run{};
    ScoreReference score;
  };
  const Reference& active() const;
  void measure_scales(const NormalisedResidual* samples, int n, const std::array<double, kNumChannels>& resolution,
                      Reference* r);
  void measure_long_run(const double* centred, int n, std::array<double, 3>* f) const;
  void innovations_long_run(std::array<double, 3>* f);
  void measure_thresholds(int n, Reference* r) const;
  std::uint64_t change_point(int length) const;
  std::uint64_t score_change_point(int length) const;
  int score_alarm_length();
  int count_alarm_length();
  std::size_t ring_at(int back) const;
  int count_last(int m) const;

  ChangeSettings settings_;
  double alpha_ = 0.0;
  double statistic_ = 0.0;
  std::uint64_t onset_ = 0;
  std::uint64_t tested_ = 0, exceedances_ = 0;
  std::uint64_t count_alarms_ = 0, score_alarms_ = 0;
  // The references, a ring of reference_lag + 1.
  std::vector<Reference> references_;
  int newest_ = -1, references_set_ = 0;

  // Scratch, sized in allocate().
  std::vector<double> work_;     ///< for quantiles
  std::vector<double> ref_d_;    ///< the reference's distances, time order
  std::vector<double> ref_ind_;  ///< its exceedance indicators, centred
  // The tested samples: a ring of indicators and sequences.
  std::vector<std::uint8_t> exceeded_;
  std::vector<std::uint64_t> sequence_;
  std::vector<SampleScore> scores_;
  std::vector<double> history_;  ///< older scores for the score reference, row-major
  int head_ = 0, size_ = 0;
};

}  // namespace wtim::estimator
