// The two scenarios of issue 7 (paper Section 4.3), end to end.
//
// Scenario 1: the 8WD skid-steer UGV with the right side slower turns right
// (clockwise seen from above: yaw rate < 0 with z up), on a radius larger than
// the kinematic (no-skid) radius, and by symmetry the mirrored command turns
// left on the same radius.
//
// Scenario 2: the 4-wheel rover on a steepening slope climbs with rising slip
// and stalls where the slope reaches atan(max DP/W) of the single wheel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "wtim/vehicle/drawbar_pull.h"
#include "wtim/vehicle/simulation.h"

namespace wtim::vehicle {
namespace {

constexpr double kDeg = wtim::kDegToRad;

struct Turn {
  double yaw_rate_rad_s = 0, speed_m_s = 0, radius_m = 0, yaw_at_5s_rad = 0;
};

/// Runs for 20 s; the steady turn is averaged over the last 8 s.
Turn run_turn(const VehicleSpec& spec) {
  Simulation sim(spec);
  Turn t;
  int n = 0;
  const long steps = std::lround(20.0 / spec.timestep_s);
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    const ChassisState c = sim.chassis();
    if (k == std::lround(5.0 / spec.timestep_s)) t.yaw_at_5s_rad = c.yaw_rad;
    if (sim.time_s() >= 12.0) {
      t.yaw_rate_rad_s += c.yaw_rate_rad_s();
      t.speed_m_s += c.forward_speed_m_s();
      ++n;
    }
    for (int i = 0; i < sim.num_wheels(); ++i) EXPECT_TRUE(sim.wheel(i).force_0_N.allFinite());
  }
  t.yaw_rate_rad_s /= n;
  t.speed_m_s /= n;
  t.radius_m = std::abs(t.speed_m_s / t.yaw_rate_rad_s);
  return t;
}

TEST(Ugv8SkidSteer, TurnsTowardTheSlowerSideOnARadiusLargerThanKinematic) {
  const VehicleSpec spec = load_vehicle_spec(WTIM_SOURCE_DIR "/data/vehicle/ugv8.toml");
  const double wl = spec.drive.left_rad_s.back(), wr = spec.drive.right_rad_s.back();
  ASSERT_GT(wl, wr) << "the scenario slows the right side";
  const double track = spec.wheels[0].position_m.y() - spec.wheels[1].position_m.y();
  const double kinematic_radius_m = 0.5 * track * (wl + wr) / (wl - wr);

  const Turn right = run_turn(spec);
  std::printf("ugv8 turn: yaw rate %.4f rad/s, speed %.4f m/s, radius %.3f m, kinematic %.3f m\n",
              right.yaw_rate_rad_s, right.speed_m_s, right.radius_m, kinematic_radius_m);
  EXPECT_LT(std::abs(right.yaw_at_5s_rad), 0.1 * kDeg) << "equal wheel speeds drive straight";
  EXPECT_LT(right.yaw_rate_rad_s, 0.0) << "turns toward the slower (right) side";
  EXPECT_GT(right.speed_m_s, 0.0);
  // Skid: the radius exceeds the kinematic one; the bound says it still turns.
  EXPECT_GT(right.radius_m, kinematic_radius_m);
  EXPECT_LT(right.radius_m, 3.0 * kinematic_radius_m);
  // Forward speed below the no-skid speed r (wl + wr) / 2.
  EXPECT_LT(right.speed_m_s, 0.25 * (wl + wr) / 2);

  VehicleSpec mirrored = spec;
  std::swap(mirrored.drive.left_rad_s, mirrored.drive.right_rad_s);
  const Turn left = run_turn(mirrored);
  EXPECT_GT(left.yaw_rate_rad_s, 0.0);
  EXPECT_NEAR(left.radius_m, right.radius_m, 1e-3 * right.radius_m);
  EXPECT_NEAR(left.speed_m_s, right.speed_m_s, 1e-3 * right.speed_m_s);
}

class RoverSlope : public ::testing::Test {
 protected:
  void SetUp() override {
    spec_ = load_vehicle_spec(WTIM_SOURCE_DIR "/data/vehicle/rover4-slope.toml");
    sim_ = std::make_unique<Simulation>(spec_);
    const SoilClass& soil = sim_->soils()[0];
    const double W = spec_.static_wheel_load_N();
    prediction_ = predict_max_slope(soil.params, soil.options, W);
    // Tolerance.  On a slope the vehicle shifts load from the front to the
    // rear wheels by +-2 h tan(theta) / L (h: COM height over the ground, L:
    // wheelbase), and DP/W depends on the load, so the wheels do not all
    // work at the single wheel's DP/W.  The bound is the spread of the
    // prediction over that load range, plus 0.5 deg for the ramp's change of
    // slope across the wheelbase (2 deg/m x 0.25 m) and the quasi-static
    // assumption.
    const double h = soil.params.radius_m() - soil.static_sinkage_m - spec_.wheels[0].position_m.z();
    const double L = spec_.wheels[0].position_m.x() - spec_.wheels[2].position_m.x();
    const double shift = 2 * h * std::tan(prediction_.slope_rad) / L;
    const double lo = predict_max_slope(soil.params, soil.options, W * (1 - shift)).slope_rad;
    const double hi = predict_max_slope(soil.params, soil.options, W * (1 + shift)).slope_rad;
    tolerance_rad_ = 0.5 * kDeg + std::max(std::abs(lo - prediction_.slope_rad), std::abs(hi - prediction_.slope_rad));
  }
  VehicleSpec spec_;
  std::unique_ptr<Simulation> sim_;
  SlopePrediction prediction_;
  double tolerance_rad_ = 0;
};

TEST_F(RoverSlope, StallsWhereTheSingleWheelDrawbarPullPredicts) {
  ASSERT_GT(prediction_.slope_rad, 5 * kDeg);
  ASSERT_LT(prediction_.slope_rad, 35 * kDeg) << "the ramp (to 40 deg) must pass the predicted limit";
  double stall_slope_rad = -1, slip_at_4deg = -1, slip_at_8deg = -1, max_after_stall = 0;
  const long steps = std::lround(80.0 / spec_.timestep_s);
  for (long k = 1; k <= steps; ++k) {
    sim_->step();
    const ChassisState c = sim_->chassis();
    const double slope = spec_.terrain.slope_deg_at(c.position_m.x()) * kDeg;
    double slip = 0;
    for (int i = 0; i < sim_->num_wheels(); ++i) slip += sim_->wheel(i).model.slip / sim_->num_wheels();
    if (slip_at_4deg < 0 && slope >= 4 * kDeg) slip_at_4deg = slip;
    if (slip_at_8deg < 0 && slope >= 8 * kDeg) slip_at_8deg = slip;
    if (sim_->time_s() > 3.0 && stall_slope_rad < 0 && c.forward_speed_m_s() <= 0.0) stall_slope_rad = slope;
    if (stall_slope_rad >= 0) max_after_stall = std::max(max_after_stall, slope);
  }
  ASSERT_GE(stall_slope_rad, 0.0) << "the rover never stalled";
  std::printf("rover stall slope %.3f deg, predicted %.3f deg (max DP/W %.4f at slip %.2f), tolerance %.3f deg\n",
              stall_slope_rad / kDeg, prediction_.slope_rad / kDeg, prediction_.max_dp_over_w, prediction_.slip_at_max,
              tolerance_rad_ / kDeg);
  EXPECT_GT(slip_at_8deg, slip_at_4deg) << "slip rises with the slope";
  EXPECT_NEAR(stall_slope_rad, prediction_.slope_rad, tolerance_rad_)
      << "stall at " << stall_slope_rad / kDeg << " deg, predicted " << prediction_.slope_rad / kDeg
      << " deg, tolerance " << tolerance_rad_ / kDeg << " deg";
  EXPECT_LT(max_after_stall, prediction_.slope_rad + tolerance_rad_) << "it never climbs beyond";
}

/// Net advance along x over the last 6 s of 14 s on a constant slope.
double advance_on_constant_slope(VehicleSpec spec, double slope_rad) {
  spec.terrain.slope_x_m = {0.0};
  spec.terrain.slope_deg = {slope_rad / kDeg};
  spec.terrain.x_min_m = -8.0;
  spec.terrain.x_max_m = 8.0;
  Simulation sim(spec);
  double x8 = 0;
  const long steps = std::lround(14.0 / spec.timestep_s);
  for (long k = 1; k <= steps; ++k) {
    sim.step();
    if (k == std::lround(8.0 / spec.timestep_s)) x8 = sim.chassis().position_m.x();
  }
  return sim.chassis().position_m.x() - x8;
}

TEST_F(RoverSlope, ClimbsBelowTheLimitAndNotAboveIt) {
  const double below = advance_on_constant_slope(spec_, prediction_.slope_rad - 2 * tolerance_rad_);
  const double above = advance_on_constant_slope(spec_, prediction_.slope_rad + 2 * tolerance_rad_);
  EXPECT_GT(below, 0.1) << "climbs a slope the soil can carry";
  EXPECT_LE(above, 0.0) << "makes no headway on a slope beyond what the soil carries";
}

}  // namespace
}  // namespace wtim::vehicle
