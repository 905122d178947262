// The score test's false-alarm rate against the stated one, whatever the
// noise's scale, with correlated errors and with glitches, and its power
// against a parameter step too small for the exceedance count: seed sweeps
// over hours of simulated time on the linear model of linear_score_drive.h
// (slow: built into estimator_statistics_test, not run under ASan).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "linear_score_drive.h"

namespace wtim::estimator {
namespace {

using namespace test_score;

TEST(ScoreTestStatistics, FalseAlarmsStayBelowTheStatedRateWhateverTheNoiseScale) {
  constexpr double kPerHour = 360.0, kHours = 2.0;
  constexpr double kConservativeAtMost = 50.0;  // the union bound over lengths and overlapping windows
  for (double sigma : {0.5, 1.0, 2.0}) {
    Plant p(7);
    p.sigma = sigma;
    const DriveRun run = drive(&p, static_cast<long>(kHours * 3600.0 / kDt_s), at_rate(kPerHour));
    std::printf("noise = stated sigma x %.1f: %ld alarms, %ld by the score test, in %.0f h at %.0f per hour\n", sigma,
                run.alarms, run.score_alarms, kHours, kPerHour);
    // Each test has half of the stated rate.
    EXPECT_LE(run.score_alarms, kPerHour / 2.0 * kHours) << "sigma x " << sigma;
    EXPECT_GE(run.score_alarms, kPerHour / 2.0 * kHours / kConservativeAtMost) << "sigma x " << sigma;
    EXPECT_LE(run.alarms, kPerHour * kHours) << "sigma x " << sigma;
  }
}

TEST(ScoreTestStatistics, OutputAndInputNoiseMisstatedApartKeepTheRate) {
  // The output sigma stated at twice or half the truth, the input's right:
  // the whitened noise's misstatement follows the sweep, and the test uses
  // each part's measured factor (score_test.h).  On this model a
  // window-wide M follows most of it too (the input's part lies along the
  // parameters it moves); through the estimator it did not (clay, slip
  // noise 0.02, sigma stated x 2: 11 false alarms in 1 h before the split,
  // 0 after; bench_change_detection --cells 54:56).
  constexpr double kPerHour = 360.0, kHours = 2.0;
  constexpr double kConservativeAtMost = 50.0;
  for (double sigma : {0.5, 2.0}) {
    Plant p(17);
    p.sigma = sigma;
    p.input_noise = true;
    const DriveRun run = drive(&p, static_cast<long>(kHours * 3600.0 / kDt_s), at_rate(kPerHour));
    std::printf("output noise = stated x %.1f, input noise as stated: %ld alarms, %ld by the score test, in %.0f h at %.0f per hour\n",
                sigma, run.alarms, run.score_alarms, kHours, kPerHour);
    EXPECT_LE(run.score_alarms, kPerHour / 2.0 * kHours) << "sigma x " << sigma;
    EXPECT_GE(run.score_alarms, kPerHour / 2.0 * kHours / kConservativeAtMost) << "sigma x " << sigma;
    EXPECT_LE(run.alarms, kPerHour * kHours) << "sigma x " << sigma;
  }
}

TEST(ScoreTestStatistics, CorrelatedErrorsWidenTheTestInsteadOfAlarming) {
  constexpr double kPerHour = 360.0, kHours = 2.0;
  Plant p(11);
  p.rho = 0.9;
  const DriveRun run = drive(&p, static_cast<long>(kHours * 3600.0 / kDt_s), at_rate(kPerHour));
  std::printf("AR(1) 0.9: %ld alarms, %ld by the score test, in %.0f h at %.0f per hour\n", run.alarms,
              run.score_alarms, kHours, kPerHour);
  EXPECT_LE(run.score_alarms, kPerHour / 2.0 * kHours);
}

TEST(ScoreTestStatistics, GlitchesAloneDoNotAlarm) {
  Plant p(13);
  p.glitch_rate = 0.005;
  const DriveRun run = drive(&p, static_cast<long>(10.0 * 3600.0 / kDt_s), ChangeSettings{});
  std::printf("glitches: %ld alarms (%ld by the score test) in 10 h at the default rate\n", run.alarms,
              run.score_alarms);
  EXPECT_LE(run.alarms, 2);
}

TEST(ScoreTestStatistics, FindsAParameterStepTheExceedanceCountMisses) {
  // A step along one parameter that moves the innovations by 0.02-1 sigma
  // with the sweep: the count of 100 samples needs about 35 % of them
  // beyond its 90 % quantile, and mostly misses it.
  constexpr long kStepAt = 3000;
  constexpr int kSeeds = 20;
  int found = 0, by_score = 0, onset_near = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    Plant p(200 + static_cast<unsigned>(seed));
    p.step << 0.0, 0.0, 1.0;
    p.step_from = kStepAt;
    const DriveRun run = drive(&p, kStepAt + 100, ChangeSettings{}, true);
    ASSERT_TRUE(run.first_alarm < 0 || run.first_alarm >= kStepAt) << "seed " << seed << ": an alarm before the step";
    if (run.first_alarm < 0) continue;
    ++found;
    std::printf("  seed %d: alarm at +%ld, onset at %+lld\n", seed, run.first_alarm - kStepAt,
                static_cast<long long>(run.first_onset) - kStepAt);
    by_score += static_cast<int>(run.score_alarms);
    // Not before the step by more than a few samples (the new window would
    // mix the soils); late is only samples lost.
    onset_near += run.first_onset + 10 >= kStepAt && run.first_onset <= static_cast<std::uint64_t>(run.first_alarm) ? 1 : 0;
  }
  std::printf("step: found in %d of %d runs within 100 samples, %d by the score test, %d with the onset from 10 samples before the step to the alarm\n",
              found, kSeeds, by_score, onset_near);
  EXPECT_GE(found, 19);
  EXPECT_GE(by_score, found - 1);
  EXPECT_EQ(onset_near, found);
}

}  // namespace
}  // namespace wtim::estimator
