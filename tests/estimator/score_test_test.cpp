// The change detector's score test (score_test.h) on the linear model of
// linear_score_drive.h: the cases a unit test can settle.  The seed sweeps
// (rates over hours, power over seeds) are score_test_statistics_test.cpp.
#include <gtest/gtest.h>

#include "linear_score_drive.h"

namespace wtim::estimator {
namespace {

using namespace test_score;

TEST(ScoreTest, AParameterStepIsFoundByTheScoreTestAfterItsOnset) {
  constexpr long kStepAt = 3000;
  Plant p(201);
  p.step << 0.0, 0.0, 1.0;
  p.step_from = kStepAt;
  const DriveRun run = drive(&p, kStepAt + 100, ChangeSettings{}, true);
  ASSERT_GE(run.first_alarm, kStepAt) << "no alarm, or one before the step";
  EXPECT_EQ(run.score_alarms, 1) << "the exceedance count alone misses this step";
  EXPECT_GE(run.first_onset + 10, static_cast<std::uint64_t>(kStepAt));
  EXPECT_LE(run.first_onset, static_cast<std::uint64_t>(run.first_alarm));
}

TEST(ScoreTest, NoScoresLeaveTheScoreTestOff) {
  ChangeDetector d;
  std::string error;
  ChangeSettings settings;
  settings.reference_lag = 0;
  ASSERT_TRUE(d.allocate(settings, kWindow, &error));
  std::vector<NormalisedResidual> r(100);
  for (auto& x : r) x.present = 0b1;
  d.set_reference(r.data(), 100, kK, kDt_s);
  EXPECT_TRUE(d.ready());
  EXPECT_FALSE(d.score_ready());
  std::vector<double> zeros(100 * kK, 0.0);
  const Eigen::Matrix3d h = Eigen::Matrix3d::Identity();
  const Theta theta = Theta::Zero();
  d.set_reference_scores(ScoreWindow{zeros.data(), 100, kK, h.data(), h.data(), theta.data()});
  EXPECT_FALSE(d.score_ready()) << "all-zero scores are failed samples, not a reference";
}

}  // namespace
}  // namespace wtim::estimator
