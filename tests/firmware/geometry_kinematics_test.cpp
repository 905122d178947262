// Eq 10-20: contact angles, shear rates and displacements, slip ratio.
#include <gtest/gtest.h>

#include "paper_cases.h"

namespace wtim {
namespace {

TEST(SlipRatio, DrivingSkidLockedAndAtRest) {
  const double r = 0.1;
  ContactState<double> s;
  s.velocity_m_s = {0.07, 0.0, 0.0};
  s.angular_velocity_rad_s = {0.0, 1.0, 0.0};  // r omega = 0.1 > v_x
  EXPECT_NEAR(slip_ratio(s, r, SlipDefinition::kLongitudinal), 0.3, 1e-15);
  s.velocity_m_s.x() = 0.2;  // skid: (0.1 - 0.2) / 0.2
  EXPECT_NEAR(slip_ratio(s, r, SlipDefinition::kLongitudinal), -0.5, 1e-15);
  s.angular_velocity_rad_s.y() = 0.0;  // locked wheel
  EXPECT_EQ(slip_ratio(s, r, SlipDefinition::kLongitudinal), -1.0);
  s.velocity_m_s.x() = 0.0;  // at rest: no division by zero
  EXPECT_EQ(slip_ratio(s, r, SlipDefinition::kLongitudinal), 0.0);
}

// The measured-speed forms invert single_wheel_state: the node and the CSV
// reader derive slip and slip angle from them, the model is driven by the state.
TEST(SlipFromSpeeds, InvertsTheSingleWheelState) {
  constexpr double kTol = 1e-14;
  const double r = 0.092;
  for (double slip : {-0.9, -0.4, 0.0, 0.2, 0.6, 0.95}) {
    for (double beta : {-0.6, 0.0, 0.3}) {
      const ContactState<double> s = single_wheel_state(r, 0.01, slip, beta, SlipDefinition::kLongitudinal);
      EXPECT_NEAR(slip_from_speeds(s.angular_velocity_rad_s.y(), s.velocity_m_s.x(), r), slip, kTol);
      EXPECT_NEAR(slip_angle_from_velocity(s.velocity_m_s.x(), s.velocity_m_s.y()), beta, kTol);
    }
  }
  EXPECT_EQ(slip_from_speeds(0.0, 0.0, r), 0.0);
  EXPECT_EQ(slip_angle_from_velocity(0.0, 0.0), 0.0);
}

TEST(SlipRatio, TotalSpeedUsesTheSpeedMagnitude) {
  const double r = 0.1;
  ContactState<double> s;
  s.velocity_m_s = {0.03, -0.04, 0.0};  // |v| = 0.05
  s.angular_velocity_rad_s = {0.0, 1.0, 0.0};
  EXPECT_NEAR(slip_ratio(s, r, SlipDefinition::kTotalSpeed), 0.5, 1e-15);
  EXPECT_NEAR(slip_ratio(s, r, SlipDefinition::kLongitudinal), 0.7, 1e-15);
}

TEST(SingleWheelState, ReproducesTheRequestedSlipForBothDefinitions) {
  for (SlipDefinition def : {SlipDefinition::kLongitudinal, SlipDefinition::kTotalSpeed}) {
    for (double s : {-1.0, -0.5, 0.0, 0.4, 1.0}) {
      for (double beta : {0.0, 20.0, 60.0}) {
        const ContactState<double> st = single_wheel_state(0.1, 0.01, s, beta * kDegToRad, def);
        EXPECT_NEAR(slip_ratio(st, 0.1, def), s, 1e-14) << "s=" << s << " beta=" << beta;
        if (st.velocity_m_s.x() > 0) {
          EXPECT_NEAR(std::atan2(-st.velocity_m_s.y(), st.velocity_m_s.x()), beta * kDegToRad, 1e-14);
        }
      }
    }
  }
}

TEST(ContactGeometry, EntryAngleAndClampedMaxStressAngle) {
  ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  const double r = c.params.radius_m();
  const ContactState<double> s = single_wheel_state(r, 0.02, 0.3, 0.0, SlipDefinition::kLongitudinal);
  const SectionGeometry<double> g = section_geometry(c.params, c.options, s, 0.0, 0.3);
  EXPECT_NEAR(std::cos(g.theta_f_rad), 1.0 - 0.02 / r, 1e-15);  // eq 11
  EXPECT_NEAR(g.theta_r_rad, -0.15 * g.theta_f_rad, 1e-15);     // eq 32
  EXPECT_NEAR(g.theta_m_rad, (0.25 + 0.5 * 0.3) * g.theta_f_rad, 1e-15);
  // Locked wheel: (a0 + a1 s) theta_f = -0.25 theta_f < theta_r, clamped (ERRATA).
  const SectionGeometry<double> locked = section_geometry(c.params, c.options, s, 0.0, -1.0);
  EXPECT_EQ(locked.theta_m_rad, locked.theta_r_rad);
}

TEST(ContactGeometry, ConcaveCircleEntryAngleFollowsTheCorrectedEq29) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_b.toml");
  const double r = c.params.radius_m(), h_g = c.params.grouser_height_m();
  for (double h : {0.5 * h_g, h_g, 1.5 * h_g, 3.0 * h_g}) {
    const ContactState<double> s = single_wheel_state(r, h, 0.2, 0.0, SlipDefinition::kLongitudinal);
    const SectionGeometry<double> g = section_geometry(c.params, c.options, s, 0.0, 0.2);
    // Compared through the cosine: acos amplifies a rounding of its argument
    // near 1 to sqrt(2 eps) ~ 1.5e-8, which has no physical meaning.
    const double h_f = g.sinkage_m;  // h itself, up to the rounding of r - (r - h)
    const double expected_cos = h_f > h_g ? (r - h_f) / (r - h_g) : 1.0;
    EXPECT_NEAR(std::cos(g.theta_fca_rad), expected_cos, 1e-15) << "h=" << h;
    if (h < h_g) {
      EXPECT_EQ(g.theta_fca_rad, 0.0);
    }
    EXPECT_LE(g.theta_fca_rad, g.theta_f_rad);
  }
}

TEST(ContactGeometry, TiltMakesSinkageLinearInY) {
  ContactState<double> s;
  s.centre_distance_m = 0.08;
  s.tilt_rad = 0.1;
  const double r = 0.1;
  // eq 10 against the geometry of a plane: the lowest point of the section
  // at y is (0, y, -r); the plane through N = (0, sin a, cos a) at distance d.
  for (double y : {-0.05, 0.0, 0.05}) {
    const double z_surface = (-s.centre_distance_m - y * std::sin(s.tilt_rad)) / std::cos(s.tilt_rad);
    EXPECT_NEAR(section_sinkage(r, s, y), z_surface + r, 1e-15);
  }
}

TEST(ShearDisplacement, IsTheIntegralOfTheShearRate) {
  // eq 15 = int_theta^theta_f v_j(theta') dtheta' / omega_y (eq 14), checked by quadrature.
  ContactState<double> s;
  s.velocity_m_s = {0.08, -0.02, 0.01};
  s.angular_velocity_rad_s = {0.03, 1.1, -0.2};
  const double r = 0.1, y = 0.02, theta_f = 0.6, theta = -0.1;
  const SectionMotion<double> m = section_motion(s, y);
  const ShearDisplacement<double> j = shear_displacement(m, r, make_angle(theta), make_angle(theta_f));
  const auto& rule = kGaussLegendre<32>;
  double jt = 0, jl = 0;
  for (int i = 0; i < 32; ++i) {
    const double th = 0.5 * (theta_f + theta) + 0.5 * (theta_f - theta) * rule.nodes[i];
    const ShearVelocity<double> v = shear_velocity(m, r, make_angle(th));
    jt += 0.5 * (theta_f - theta) * rule.weights[i] * v.tangential_m_s;
    jl += 0.5 * (theta_f - theta) * rule.weights[i] * v.lateral_m_s;
  }
  EXPECT_NEAR(j.tangential_m, jt / 1.1, 1e-14);
  EXPECT_NEAR(j.lateral_m, jl / 1.1, 1e-14);
}

TEST(ShearVelocity, IsThePointVelocityInTheContactFrame) {
  // eq 13-14 against v + omega x P decomposed on the tangent e_theta and y.
  ContactState<double> s;
  s.velocity_m_s = {0.08, -0.02, 0.01};
  s.angular_velocity_rad_s = {0.03, 1.1, -0.2};
  const double r = 0.1, y = -0.03, theta = 0.4;
  const Vec3<double> P(r * std::sin(theta), y, -r * std::cos(theta));
  const Vec3<double> v = s.velocity_m_s + s.angular_velocity_rad_s.cross(P);
  const Vec3<double> e_theta(std::cos(theta), 0.0, std::sin(theta));
  const ShearVelocity<double> j = shear_velocity(section_motion(s, y), r, make_angle(theta));
  EXPECT_NEAR(j.tangential_m_s, -v.dot(e_theta), 1e-15);
  EXPECT_NEAR(j.lateral_m_s, v.y(), 1e-15);
}

}  // namespace
}  // namespace wtim
