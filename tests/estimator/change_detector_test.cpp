// The change detector on its own, fed innovations drawn from known
// distributions (no model): its false-alarm rate against the stated one,
// scale-freedom, robustness to glitches, correlated errors, and the delay
// and change point of a shift.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "wtim/estimator/change_detector.h"

namespace wtim::estimator {
namespace {

constexpr double kDt_s = 0.1;       // 10 Hz, as the node's block means
constexpr int kReference = 200;     // the online window
constexpr int kSolveEvery = 10;     // a new reference every 10 samples, as the estimator
constexpr int kFreeCount = 3;

/// Innovations of two channels: white or AR(1) Gaussian noise of scale
/// `sigma` (in units of the stated sigma), with a mean `shift` from sample
/// `shift_from` on, and glitches of 10-50 sigma at `glitch_rate`.
struct Stream {
  double sigma = 1.0, rho = 0.0, shift = 0.0, glitch_rate = 0.0;
  long shift_from = -1;
  std::mt19937_64 rng;
  std::normal_distribution<double> gauss{0.0, 1.0};
  std::uniform_real_distribution<double> unit{0.0, 1.0};
  std::array<double, 2> state{};
  long n = 0;

  explicit Stream(unsigned seed) : rng(seed) {}
  NormalisedResidual next() {
    NormalisedResidual r;
    r.present = 0b11;
    for (std::size_t c = 0; c < 2; ++c) {
      state[c] = rho * state[c] + std::sqrt(1.0 - rho * rho) * gauss(rng);
      r.r[c] = sigma * state[c] + (shift_from >= 0 && n >= shift_from ? shift : 0.0);
      if (unit(rng) < glitch_rate) r.r[c] += (unit(rng) < 0.5 ? -1 : 1) * sigma * (10.0 + 40.0 * unit(rng));
    }
    ++n;
    return r;
  }
};

struct DriveResult {
  long alarms = 0;
  long first_alarm = -1;
  std::uint64_t first_onset = 0;
};

/// Drives the detector as the estimator does: a reference from the last 200
/// samples every 10, each new sample tested against it.  The reference
/// holds the residuals after the fit, which for a shift absorbs part of it;
/// here it holds the raw innovations, a detector-only test.
DriveResult drive(Stream* s, long samples, const ChangeSettings& settings, bool stop_at_first = false) {
  ChangeDetector d;
  std::string error;
  EXPECT_TRUE(d.allocate(settings, kReference, &error)) << error;
  std::vector<NormalisedResidual> history;
  DriveResult run;
  for (long i = 0; i < samples; ++i) {
    const NormalisedResidual r = s->next();
    if (d.ready() && d.update(d.distance(r), static_cast<std::uint64_t>(i))) {
      ++run.alarms;
      if (run.first_alarm < 0) {
        run.first_alarm = i;
        run.first_onset = d.onset();
      }
      if (stop_at_first) return run;
      d.reset();
      history.clear();  // as the estimator: the window restarts
    }
    history.push_back(r);
    if (history.size() >= static_cast<std::size_t>(settings.min_reference) && i % kSolveEvery == 0) {
      const std::size_t n = std::min<std::size_t>(history.size(), kReference);
      d.set_reference(history.data() + history.size() - n, static_cast<int>(n), kFreeCount, kDt_s);
    }
  }
  return run;
}

/// A design rate high enough to be measured in minutes of simulated time.
ChangeSettings measurable_rate(double per_hour) {
  ChangeSettings s;
  s.false_alarms_per_hour = per_hour;
  return s;
}

TEST(ChangeDetector, FalseAlarmsStayBelowTheStatedRateWhateverTheNoiseScale) {
  constexpr double kPerHour = 360.0;   // one per 10 s at the design rate: measurable
  constexpr double kHours = 2.0;
  constexpr double kConservativeAtMost = 50.0;  // the union bound over lengths and overlapping windows
  for (double sigma : {0.5, 1.0, 2.0}) {        // the true noise over the stated sigma
    Stream s(7);
    s.sigma = sigma;
    const DriveResult run = drive(&s, static_cast<long>(kHours * 3600.0 / kDt_s), measurable_rate(kPerHour));
    std::printf("noise = stated sigma x %.1f: %ld false alarms in %.0f h at a design rate of %.0f per hour\n", sigma,
                run.alarms, kHours, kPerHour);
    // The union bound makes the stated rate an upper limit; a detector that
    // never alarms at this rate would be far more conservative than stated.
    EXPECT_LE(run.alarms, kPerHour * kHours) << "sigma x " << sigma;
    // Without scores the count is the only test, with its half of the rate.
    EXPECT_GE(run.alarms, kPerHour / 2.0 * kHours / kConservativeAtMost)
        << "sigma x " << sigma << ": far below the design";
  }
}

TEST(ChangeDetector, CorrelatedErrorsInflateTheThresholdInsteadOfAlarming) {
  constexpr double kPerHour = 360.0, kHours = 2.0;
  Stream s(11);
  s.rho = 0.9;  // AR(1), as a slowly drifting ground-speed error
  const DriveResult run = drive(&s, static_cast<long>(kHours * 3600.0 / kDt_s), measurable_rate(kPerHour));
  std::printf("AR(1) 0.9: %ld false alarms in %.0f h at a design rate of %.0f per hour\n", run.alarms, kHours, kPerHour);
  EXPECT_LE(run.alarms, kPerHour * kHours);
}

TEST(ChangeDetector, GlitchesAloneDoNotAlarm) {
  // 0.5 % of samples 10-50 sigma off, at the default rate: over 10 h, the
  // design expects 0.5 false alarms.
  Stream s(13);
  s.glitch_rate = 0.005;
  const DriveResult run = drive(&s, static_cast<long>(10.0 * 3600.0 / kDt_s), ChangeSettings{});
  std::printf("glitches: %ld false alarms in 10 h at the default rate\n", run.alarms);
  EXPECT_LE(run.alarms, 2);
}

TEST(ChangeDetector, AnAbruptShiftIsFoundWithinTheShortTestAndItsOnsetLocated) {
  constexpr long kShiftAt = 2000;
  Stream s(17);
  s.shift = 6.0;  // a new soil: every innovation several sigma off
  s.shift_from = kShiftAt;
  const DriveResult run = drive(&s, kShiftAt + 400, ChangeSettings{}, /*stop_at_first=*/true);
  ASSERT_GE(run.first_alarm, kShiftAt) << "an alarm before the shift";
  EXPECT_LE(run.first_alarm, kShiftAt + 10) << "the 10-sample test should find it";
  EXPECT_GE(run.first_onset, static_cast<std::uint64_t>(kShiftAt));
  EXPECT_LE(run.first_onset, static_cast<std::uint64_t>(kShiftAt + 2));
}

TEST(ChangeDetector, ASmallShiftIsFoundByTheLongTest) {
  constexpr long kShiftAt = 2000;
  int found = 0;
  constexpr int kSeeds = 20;
  for (int seed = 0; seed < kSeeds; ++seed) {
    Stream s(100 + static_cast<unsigned>(seed));
    s.shift = 1.5;
    s.shift_from = kShiftAt;
    const DriveResult run = drive(&s, kShiftAt + 100, ChangeSettings{}, true);
    if (run.first_alarm >= kShiftAt) ++found;
  }
  EXPECT_GE(found, 19) << "a 1.5 sigma shift within 10 s";
}

TEST(ChangeDetector, RejectsSettingsThatCannotWork) {
  ChangeDetector d;
  std::string error;
  ChangeSettings s;
  s.exceed_probability = 0.7;
  EXPECT_FALSE(d.allocate(s, kReference, &error));
  EXPECT_NE(error.find("change_exceed_probability"), std::string::npos) << error;
  s = ChangeSettings{};
  s.false_alarms_per_hour = 0.0;
  EXPECT_FALSE(d.allocate(s, kReference, &error));
  s = ChangeSettings{};
  s.test_lengths = {0, 0, 0};
  EXPECT_FALSE(d.allocate(s, kReference, &error));
}

TEST(ChangeDetector, IsNotReadyOnAShortReference) {
  ChangeDetector d;
  std::string error;
  ChangeSettings settings;
  settings.reference_lag = 0;  // the newest reference is the one in use
  ASSERT_TRUE(d.allocate(settings, kReference, &error));
  Stream s(3);
  std::vector<NormalisedResidual> r;
  for (int i = 0; i < 49; ++i) r.push_back(s.next());
  d.set_reference(r.data(), 49, kFreeCount, kDt_s);
  EXPECT_FALSE(d.ready());
  r.push_back(s.next());
  d.set_reference(r.data(), 50, kFreeCount, kDt_s);
  EXPECT_TRUE(d.ready());
  EXPECT_FALSE(d.update(std::nan(""), 1)) << "one sample is no alarm";
}

}  // namespace
}  // namespace wtim::estimator
