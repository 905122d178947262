// The effect hooks at each point of action (effects/effect.h), through the
// two effects that use the new ones: a rut (contact geometry) and rim
// friction (shear stress, with a parameter in degrees).  Each is checked by a
// property that follows from its physics, not by a recorded number.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "paper_cases.h"
#include "wtim/adaptive_reference.h"
#include "wtim/measurement.h"

namespace wtim {
namespace {

using test::kRoundoffRel;  // the same integral by two routes

ModelConfig fjs1() { return test::paper_config("table4_fjs1_wheel_a.toml"); }

WheelOutput<double> at(const ModelConfig& c, double h, double s, double beta_deg) {
  WheelOutput<double> o;
  const Status st = evaluate_at_sinkage(c.params, c.options, h, s, beta_deg * kDegToRad, &o);
  EXPECT_TRUE(st.ok()) << st.field << " " << st.reason;
  return o;
}

void expect_same_wrench(const WheelOutput<double>& a, const WheelOutput<double>& b, double r, const char* what) {
  EXPECT_LE(test::wrench_rel_diff(a.wrench, b.wrench, r), kRoundoffRel) << what;
}

ModelConfig with_rut(double depth_m) {
  ModelConfig c = fjs1();
  c.options.enable<Rut>();
  c.params[effect_param<Rut>(0)] = depth_m;
  return c;
}

TEST(RutEffect, IsTheBaseModelAtTheContactSinkage) {
  const ModelConfig base = fjs1();
  const double r = base.params.radius_m();
  for (double depth : {0.004, 0.01}) {
    const ModelConfig rut = with_rut(depth);
    for (double s : {-0.3, 0.2, 0.6}) {
      const WheelOutput<double> measured = at(rut, 0.025, s, 5.0);
      const WheelOutput<double> contact = at(base, 0.025 - depth, s, 5.0);
      expect_same_wrench(measured, contact, r, "rut");
      EXPECT_DOUBLE_EQ(measured.sinkage_m, 0.025) << "the sinkage channel reads the measured sinkage";
      EXPECT_DOUBLE_EQ(measured.theta_f_rad, contact.theta_f_rad) << "the contact angles are the contact's";
    }
  }
}

TEST(RutEffect, AWheelAboveTheRutFloorCarriesNothing) {
  const WheelOutput<double> o = at(with_rut(0.02), 0.015, 0.3, 0.0);
  EXPECT_EQ(o.wrench.force_N.norm(), 0.0);
  EXPECT_EQ(o.sinkage_m, 0.015);
}

TEST(RutEffect, RaisesTheEquilibriumSinkageByItsDepth) {
  const ModelConfig base = fjs1();
  const double load_N = 64.68;
  for (double s : {0.0, 0.4}) {
    const double h0 = test::equilibrium_sinkage(base, load_N, s, 0.0);
    const double h1 = test::equilibrium_sinkage(with_rut(0.006), load_N, s, 0.0);
    ASSERT_GT(h0, 0.0);
    EXPECT_NEAR(h1 - h0, 0.006, 1e-6) << s;  // the solver's sinkage tolerance
  }
}

TEST(RutEffect, TheAdaptiveReferenceSeesTheSameSurface) {
  const ModelConfig rut = with_rut(0.005);
  const ModelConfig base = fjs1();
  WheelOutput<double> a, b;
  ASSERT_TRUE(evaluate_reference_at_sinkage(rut.params, rut.options, 0.025, 0.3, 4.0 * kDegToRad, &a).ok());
  ASSERT_TRUE(evaluate_reference_at_sinkage(base.params, base.options, 0.020, 0.3, 4.0 * kDegToRad, &b).ok());
  EXPECT_LE(test::wrench_rel_diff(a.wrench, b.wrench, base.params.radius_m()), 1e-9);
}

ModelConfig with_rim_friction(double delta_deg, double cohesion_Pa) {
  ModelConfig c = fjs1();
  c.params[Param::kCohesion] = cohesion_Pa;
  c.options.enable<RimFriction>();
  c.params[effect_param<RimFriction>(0)] = delta_deg * kDegToRad;
  return c;
}

TEST(RimFrictionEffect, ChangesNothingWhereTheSoilShearsFirst) {
  // c = 0 and delta >= phi: the soil's strength sigma tan(phi) is below the
  // interface's sigma tan(delta) at every point.
  ModelConfig base = fjs1();
  base.params[Param::kCohesion] = 0.0;
  const double phi_deg = base.params.friction_angle_rad() / kDegToRad;
  const ModelConfig on = with_rim_friction(phi_deg + 1.0, 0.0);
  for (double s : {-0.4, 0.1, 0.7}) {
    expect_same_wrench(at(on, 0.02, s, 8.0), at(base, 0.02, s, 8.0), base.params.radius_m(), "delta > phi");
  }
}

TEST(RimFrictionEffect, ASmootherRimPullsLessAndNeedsLessTorque) {
  const double c = fjs1().params.cohesion_Pa();
  double last_torque = 0.0, last_drawbar = -1e30;
  for (double delta_deg : {5.0, 15.0, 25.0, 35.0}) {
    const WheelOutput<double> o = at(with_rim_friction(delta_deg, c), 0.02, 0.4, 0.0);
    EXPECT_GT(o.torque_Nm(), last_torque) << delta_deg;
    EXPECT_GT(o.wrench.force_N.x(), last_drawbar) << delta_deg;
    last_torque = o.torque_Nm();
    last_drawbar = o.wrench.force_N.x();
  }
  // No delta makes a rim pull more than the soil allows.
  EXPECT_LE(last_torque, at(fjs1(), 0.02, 0.4, 0.0).torque_Nm() * (1.0 + kRoundoffRel));
}

TEST(RimFrictionEffect, ItsKeyIsInDegrees) {
  const std::string base = std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml";
  const auto parse = [&](const std::string& extra) {
    std::ifstream in(base);
    std::stringstream text;
    text << in.rdbuf() << extra;
    return read_model_config(ConfigReader::from_string(text.str(), "rim.toml"));
  };
  const ModelConfig c = parse("\n[effects.rim_friction]\nangle_deg = 20\n");
  EXPECT_DOUBLE_EQ(c.params[effect_param<RimFriction>(0)], 20.0 * kDegToRad);
  EXPECT_DOUBLE_EQ(parse("\n[effects.rim_friction]\n").params[effect_param<RimFriction>(0)],
                   RimFriction::kParams[0].default_si);
  try {
    parse("\n[effects.rim_friction]\nangle_deg = 75\n");
    ADD_FAILURE() << "75 deg is outside the bounds";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'effects.rim_friction.angle_deg' = 75"), std::string::npos) << what;
  }
}

TEST(EffectHooks, NoPointwiseWorkWithoutAPointwiseEffect) {
  ModelConfig c = fjs1();
  EXPECT_FALSE(any_pointwise_stress_effect(c.options));
  c.options.enable<Rut>();
  c.options.enable<FrontBulldozing>();
  EXPECT_FALSE(any_pointwise_stress_effect(c.options)) << "geometry and wrench effects act once";
  c.options.enable<RimFriction>();
  EXPECT_TRUE(any_pointwise_stress_effect(c.options));
}

}  // namespace
}  // namespace wtim
