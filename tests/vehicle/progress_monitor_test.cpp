// ProgressMonitor, the stall rule of summary.json: a vehicle that advances is
// not stalled, one that stands or slides back while driving is, and one that
// was told to stop is not.
#include <gtest/gtest.h>

#include "wtim/vehicle/progress_monitor.h"

namespace wtim::vehicle {
namespace {

constexpr double kDt = 0.001;
const Eigen::Vector3d kForward = Eigen::Vector3d::UnitX();

/// x(t) for t in [0, T], driving or not, into a fresh monitor.
template <typename X>
ProgressMonitor run(double T_s, X x_of_t, bool driving = true) {
  ProgressMonitor m;
  for (double t = 0.0; t <= T_s; t += kDt) m.record(t, Eigen::Vector3d(x_of_t(t), 0.0, 0.0), kForward, driving);
  return m;
}

TEST(ProgressMonitor, AdvancingIsNotAStall) {
  const ProgressMonitor m = run(10.0, [](double t) { return 0.18 * t; });
  EXPECT_FALSE(m.stalled());
  EXPECT_NEAR(m.distance_m(), 1.8, 1e-3);
}

TEST(ProgressMonitor, StandingOrSlidingBackWhileDrivingIsAStall) {
  // Climbs for 8 s, then stands still for 4 s: the window (3 s) sees no progress.
  const ProgressMonitor stand = run(12.0, [](double t) { return t < 8.0 ? 0.18 * t : 1.44; });
  EXPECT_TRUE(stand.stalled());
  const ProgressMonitor slide = run(12.0, [](double t) { return t < 8.0 ? 0.18 * t : 1.44 - 0.1 * (t - 8.0); });
  EXPECT_TRUE(slide.stalled());
  EXPECT_NEAR(slide.max_distance_m(), 1.44, 1e-3);
  EXPECT_NEAR(slide.x_at_max_distance_m(), 1.44, 1e-3);
  EXPECT_NEAR(slide.distance_m(), 1.04, 1e-3);
}

TEST(ProgressMonitor, AStallIsKeptWhenTheVehicleClimbsAgain) {
  // Climbs, slides back for 4 s, then climbs again to the end of the run.
  const ProgressMonitor m = run(20.0, [](double t) {
    return t < 8.0 ? 0.18 * t : t < 12.0 ? 1.44 - 0.1 * (t - 8.0) : 1.04 + 0.1 * (t - 12.0);
  });
  EXPECT_TRUE(m.stalled());
  EXPECT_NEAR(m.stall_time_s(), 10.0, 0.5);  // 3 s after the climb ended, within a slide
  EXPECT_NEAR(m.stall_x_m(), 1.44, 1e-3);
  EXPECT_NEAR(m.x_at_max_distance_m(), 1.84, 1e-2);
}

TEST(ProgressMonitor, StandingWithoutACommandIsNotAStall) {
  EXPECT_FALSE(run(10.0, [](double) { return 0.0; }, false).stalled());
  EXPECT_FALSE(run(2.0, [](double) { return 0.0; }).stalled()) << "shorter than the window: no verdict";
}

}  // namespace
}  // namespace wtim::vehicle
