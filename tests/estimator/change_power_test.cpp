// The change detector's power through the whole online estimator (issue 16,
// item 4), a short seeded version of bench_change_detection's step runs: a
// step of the soil at the accuracy bounds (phi 1.5 deg, c its bound, K 15 %)
// on FJS-1 with a stated slip noise of 0.01, after 60 s on the first soil.
// The issue asks for >= 95 % within 10 s.  Before the score test
// (score_test.h) the exceedance count found 14 of 30 such steps.
#include <gtest/gtest.h>

#include <cstdio>

#include "accuracy_case.h"
#include "online_stream.h"
#include "sweep_drive.h"
#include "wtim/estimator/online_estimator.h"
#include "wtim/estimator/prior.h"

namespace wtim::estimator {
namespace {

constexpr double kWarmup_s = 60.0, kDetectWithin_s = 10.0;
constexpr double kSlipStd = 0.01;

struct StepRun {
  bool alarm_before = false;
  bool found = false;
};

StepRun step_run(int kind, unsigned seed) {
  const test::AccuracyCase c = test::accuracy_cases()[0];  // FJS-1
  const ModelConfig a = test::paper_config(c.file);
  test::DriveNoise noise;
  noise.slip_std = kSlipStd;
  noise.state_input_sigma = true;
  test::SweepDrive d(c, noise, seed);
  d.set_truth(a);
  OnlineEstimator est;
  const ModelConfig start = test::generic_start(a, c.shear_param);
  const FreeParameters free = FreeParameters::parse(c.free);
  EXPECT_TRUE(est.init(start, free, weak_prior(free, start.params), NoiseConfig{}, test::iteration_bounded_settings()))
      << est.error();
  d.drive(&est, kWarmup_s);
  StepRun r;
  const std::uint64_t before = est.changes_detected();
  r.alarm_before = before > 0;
  d.set_truth(test::stepped_at_accuracy_bound(c, a, kind));
  d.drive(&est, d.time_s() + kDetectWithin_s);
  r.found = est.changes_detected() > before;
  return r;
}

TEST(ChangePower, AStepAtTheAccuracyBoundsIsFoundWithinTenSecondsUnderSlipNoise) {
  constexpr int kSeeds = 8;
  int runs = 0, found = 0, alarms_before = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    for (int kind = 0; kind < 3; ++kind) {
      const StepRun r = step_run(kind, 9000u + static_cast<unsigned>(10 * seed + kind));
      ++runs;
      found += r.found ? 1 : 0;
      alarms_before += r.alarm_before ? 1 : 0;
    }
  }
  std::printf("found %d of %d steps within %.0f s; %d runs alarmed in the 60 s before\n", found, runs,
              kDetectWithin_s, alarms_before);
  // >= 95 % is the goal; at 24 runs a detector at 98 % finds fewer than 22
  // in about 1 % of seeds' sets.
  EXPECT_GE(found, 22);
  EXPECT_LE(alarms_before, 1);
}

}  // namespace
}  // namespace wtim::estimator
