// The WTIM force element: the same wrench as the single-wheel evaluator,
// frame invariance, the edges of the model's domain, and the soil damper.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "wtim/config/model_config.h"
#include "wtim/evaluator.h"
#include "wtim/vehicle/wheel_force.h"

namespace wtim::vehicle {
namespace {

constexpr double kRelTol = 1e-9;

class WheelForce : public ::testing::Test {
 protected:
  void SetUp() override {
    const ModelConfig c = load_model_config(WTIM_SOURCE_DIR "/data/paper/table6_ugv_clay.toml");
    soils_[0] = make_soil_class("clay", c.params, c.options, 588.6, 1.0, 9.81);
    Params<double> weak = c.params;
    weak[Param::kCohesion] *= 0.5;
    soils_[1] = make_soil_class("weak clay", weak, c.options, 588.6, 1.0, 9.81);
    road_ = Road{&flat_, &map_, soils_, 2};
    r_ = c.params.radius_m();
  }
  WheelResult run(const WheelKinematics& k) const {
    WheelResult out;
    wheel_wrench(road_, WheelForceSettings{}, k, &out);
    return out;
  }
  /// A driving wheel at sinkage h and slip s, heading along x, level carrier.
  WheelKinematics driving(double h, double s, double V = kNominalSpeed_m_s) const {
    WheelKinematics k;
    k.p_centre_0_m = Eigen::Vector3d(1.0, 2.0, r_ - h);
    k.v_centre_0_m_s = Eigen::Vector3d((1 - s) * V, 0, 0);
    k.spin_rad_s = V / r_;
    return k;
  }

  Heightfield flat_{-20, -20, 1.0, 41, 41, [](double, double) { return 0.0; }};
  SoilMap map_{-20, -20, 1.0, 41, 41, [](double x, double) -> std::uint8_t { return x > 10 ? 1 : 0; }};
  SoilClass soils_[2];
  Road road_;
  double r_ = 0;
};

void expect_vec_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double rel) {
  EXPECT_LE((a - b).norm(), rel * std::max(1.0, b.norm())) << "a = " << a.transpose() << ", b = " << b.transpose();
}

TEST_F(WheelForce, EqualsTheSingleWheelEvaluatorOnLevelGround) {
  for (double s : {0.0, 0.2, 0.6, 1.0}) {
    const double h = soils_[0].static_sinkage_m;
    const WheelResult w = run(driving(h, s));
    WheelOutput<double> ref;
    ASSERT_TRUE(evaluate_at_sinkage(soils_[0].params, soils_[0].options, h, s, 0.0, &ref).ok());
    EXPECT_EQ(w.events, 0u);
    expect_vec_near(w.force_0_N, ref.wrench.force_N, kRelTol);
    expect_vec_near(w.moment_0_Nm, ref.wrench.moment_Nm, kRelTol);
    EXPECT_NEAR(w.model.slip, s, 1e-12);
  }
}

TEST_F(WheelForce, WrenchTurnsWithTheVehicleHeading) {
  const WheelKinematics k0 = driving(0.01, 0.3);
  const WheelResult w0 = run(k0);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  WheelKinematics k = k0;
  k.R_01 = R;
  k.v_centre_0_m_s = R * k0.v_centre_0_m_s;
  const WheelResult w = run(k);
  expect_vec_near(w.force_0_N, R * w0.force_0_N, kRelTol);
  expect_vec_near(w.moment_0_Nm, R * w0.moment_0_Nm, kRelTol);
}

TEST_F(WheelForce, DrivingBackwardMirrorsDrivingForward) {
  WheelKinematics back = driving(0.01, 0.3);
  back.v_centre_0_m_s = -back.v_centre_0_m_s;
  back.spin_rad_s = -back.spin_rad_s;
  const WheelResult f = run(driving(0.01, 0.3)), b = run(back);
  EXPECT_TRUE(b.state.velocity_m_s.x() > 0.0);  // eq 6 half turn taken
  EXPECT_NEAR(b.force_0_N.x(), -f.force_0_N.x(), kRelTol * std::abs(f.force_0_N.x()));
  EXPECT_NEAR(b.force_0_N.z(), f.force_0_N.z(), kRelTol * f.force_0_N.z());
  EXPECT_NEAR(b.moment_0_Nm.y(), -f.moment_0_Nm.y(), kRelTol * std::abs(f.moment_0_Nm.y()));
}

TEST_F(WheelForce, CounterSpinIsFiniteAndContinuousAtTheDomainEdges) {
  // Spin forward at 4 rad/s (rim 1 m/s) while the body moves from 1.5 m/s
  // backward to 1.5 m/s forward: slip leaves [-1, 1] for every v_x < 0.
  const double h = soils_[0].static_sinkage_m;
  for (double vx = -1.5; vx <= 1.5; vx += 0.01) {
    WheelKinematics k = driving(h, 0.0);
    k.spin_rad_s = 4.0;
    k.v_centre_0_m_s = Eigen::Vector3d(vx, 0.05, 0.0);
    const WheelResult w = run(k);
    ASSERT_TRUE(w.status.ok()) << "v_x " << vx << ": " << w.status.field << " " << w.status.reason;
    ASSERT_TRUE(w.force_0_N.allFinite() && w.moment_0_Nm.allFinite());
    if (vx < -1e-9) {
      EXPECT_TRUE(w.has(WheelEvent::kCounterSpinSpin) || w.has(WheelEvent::kCounterSpinSlide));
      EXPECT_GT(w.force_0_N.x(), 0.0) << "a wheel spinning forward pushes forward, v_x " << vx;
    }
  }
  // Continuity across v_x = 0 (slip 1 from both sides).
  WheelKinematics a = driving(h, 0.0), b = driving(h, 0.0);
  a.spin_rad_s = b.spin_rad_s = 4.0;
  a.v_centre_0_m_s.x() = 1e-7;
  b.v_centre_0_m_s.x() = -1e-7;
  const WheelResult wa = run(a), wb = run(b);
  EXPECT_TRUE(wb.has(WheelEvent::kCounterSpinSpin));
  expect_vec_near(wb.force_0_N, wa.force_0_N, 1e-5);
  // Continuity across omega = 0 while sliding backward (slip -1 from both sides).
  WheelKinematics c = driving(h, 0.0), e = driving(h, 0.0);
  c.v_centre_0_m_s.x() = e.v_centre_0_m_s.x() = -0.5;
  c.spin_rad_s = 1e-7;
  e.spin_rad_s = -1e-7;
  const WheelResult wc = run(c), we = run(e);
  EXPECT_TRUE(wc.has(WheelEvent::kCounterSpinSlide));
  expect_vec_near(wc.force_0_N, we.force_0_N, 1e-5);
}

TEST_F(WheelForce, AirborneWheelHasNoWrench) {
  WheelKinematics k = driving(-0.01, 0.2);  // 1 cm above the ground
  const WheelResult w = run(k);
  EXPECT_TRUE(w.has(WheelEvent::kAirborne));
  EXPECT_EQ(w.force_0_N.norm(), 0.0);
  EXPECT_EQ(w.moment_0_Nm.norm(), 0.0);
}

TEST_F(WheelForce, DeepSinkageIsHeldAtTheLimitNotNaN) {
  const WheelResult w = run(driving(0.24, 0.2));
  EXPECT_TRUE(w.has(WheelEvent::kSinkageClamped));
  EXPECT_TRUE(w.status.ok());
  EXPECT_NEAR(w.model.sinkage_m, WheelForceSettings{}.max_sinkage_fraction * r_, 1e-9);
  EXPECT_TRUE(w.force_0_N.allFinite());
}

TEST_F(WheelForce, DamperResistsNormalMotionButNeverPulls) {
  const double h = soils_[0].static_sinkage_m;
  WheelKinematics k = driving(h, 0.2);
  const double fz0 = run(k).force_0_N.z();
  k.v_centre_0_m_s.z() = -0.02;  // sinking (v_z also enters the model's shear rates, eq 14)
  const WheelResult down = run(k);
  EXPECT_NEAR(down.damper_N, soils_[0].normal_damping_N_s_m * 0.02, 1e-9 * fz0);
  EXPECT_NEAR(down.force_0_N.z() - down.model.wrench.force_N.z(), down.damper_N, 1e-9 * fz0);
  EXPECT_GT(down.force_0_N.z(), fz0);
  k.v_centre_0_m_s.z() = 5.0;  // rising fast: the damper would pull
  const WheelResult up = run(k);
  EXPECT_TRUE(up.has(WheelEvent::kDamperLimited));
  EXPECT_NEAR(up.force_0_N.z(), 0.0, 1e-9);
  // At first touch the damper is off: no sticky force.
  WheelKinematics touch = driving(1e-9, 0.2);
  touch.v_centre_0_m_s.z() = 1.0;
  EXPECT_GE(run(touch).force_0_N.z(), 0.0);
}

TEST_F(WheelForce, StandstillHasNoInPlaneForce) {
  WheelKinematics k = driving(soils_[0].static_sinkage_m, 0.0);
  k.v_centre_0_m_s.setZero();
  k.spin_rad_s = 0.0;
  const WheelResult w = run(k);
  EXPECT_TRUE(w.has(WheelEvent::kStandstillBlend));
  EXPECT_EQ(w.force_0_N.x(), 0.0);
  EXPECT_EQ(w.force_0_N.y(), 0.0);
  // Normal stress only (no shear at rest): still carries most of the load.
  EXPECT_NEAR(w.force_0_N.z(), soils_[0].static_load_N, 0.2 * soils_[0].static_load_N);
}

TEST_F(WheelForce, SoilMapSelectsTheClassUnderTheWheel) {
  WheelKinematics k = driving(0.01, 0.3);
  const WheelResult on_clay = run(k);
  k.p_centre_0_m.x() = 15.0;
  const WheelResult on_weak = run(k);
  EXPECT_EQ(on_clay.soil_class, 0);
  EXPECT_EQ(on_weak.soil_class, 1);
  EXPECT_LT(on_weak.force_0_N.x(), on_clay.force_0_N.x());  // half the cohesion, less thrust
}

}  // namespace
}  // namespace wtim::vehicle
