// Bad input gets a status that names the field and the value; nothing
// non-finite ever leaves the evaluator.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "paper_cases.h"

namespace wtim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void expect_all_zero(const WheelOutput<double>& o) {
  EXPECT_EQ(o.wrench.force_N, Vec3<double>::Zero());
  EXPECT_EQ(o.wrench.moment_Nm, Vec3<double>::Zero());
}

struct BadParam {
  Param id;
  double value;  // SI
};

TEST(BadInput, EveryNonFiniteParameterIsNamed) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_b.toml");
  for (const ParamInfo& info : kParamInfo) {
    for (double bad : {kNaN, kInf, -kInf}) {
      Params<double> p = c.params;
      p[info.id] = bad;
      WheelOutput<double> o;
      const Status st = evaluate_at_sinkage(p, c.options, 0.02, 0.3, 0.1, &o);
      EXPECT_EQ(st.code, StatusCode::kInvalidParameter) << info.path;
      EXPECT_STREQ(st.field, info.path);
      expect_all_zero(o);
    }
  }
}

TEST(BadInput, OutOfDomainParametersAreNamedWithTheirConfigValue) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_b.toml");
  const BadParam cases[] = {{Param::kRadius, 0.0},
                            {Param::kRadius, -0.1},
                            {Param::kWidth, 0.0},
                            {Param::kFrictionAngle, 0.0},
                            {Param::kFrictionAngle, 95 * kDegToRad},
                            {Param::kSinkageExponent, 0.0},
                            {Param::kGrouserAreaRatio, 1.5},
                            {Param::kGrouserAreaRatio, -0.1},
                            {Param::kGrouserHeight, 0.1},
                            {Param::kCohesion, -1.0},
                            {Param::kShearModulus, 0.0}};
  for (const BadParam& b : cases) {
    Params<double> p = c.params;
    p[b.id] = b.value;
    WheelOutput<double> o;
    const Status st = evaluate_at_sinkage(p, c.options, 0.02, 0.3, 0.1, &o);
    EXPECT_EQ(st.code, StatusCode::kInvalidParameter) << param_info(b.id).path;
    EXPECT_STREQ(st.field, param_info(b.id).path);
    EXPECT_DOUBLE_EQ(st.value, b.value / param_info(b.id).config_to_si);
    expect_all_zero(o);
  }
}

TEST(BadInput, SinkageAtOrBeyondTheRadiusIsOutsideTheModel) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  for (double h : {c.params.radius_m(), 0.1, 1.0}) {
    WheelOutput<double> o;
    const Status st = evaluate_at_sinkage(c.params, c.options, h, 0.3, 0.0, &o);
    EXPECT_EQ(st.code, StatusCode::kSinkageBeyondRadius);
    EXPECT_STREQ(st.field, "sinkage_m");
    EXPECT_EQ(st.value, h);
    expect_all_zero(o);
  }
}

TEST(BadInput, MotionInputsAreChecked) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  WheelOutput<double> o;
  EXPECT_STREQ(evaluate_at_sinkage(c.params, c.options, -0.01, 0.3, 0.0, &o).field, "sinkage_m");
  EXPECT_STREQ(evaluate_at_sinkage(c.params, c.options, kNaN, 0.3, 0.0, &o).field, "sinkage_m");
  EXPECT_STREQ(evaluate_at_sinkage(c.params, c.options, 0.02, 1.5, 0.0, &o).field, "slip");
  EXPECT_STREQ(evaluate_at_sinkage(c.params, c.options, 0.02, kNaN, 0.0, &o).field, "slip");
  EXPECT_STREQ(evaluate_at_sinkage(c.params, c.options, 0.02, 0.3, kPi / 2, &o).field, "slip_angle_deg");
  ContactState<double> s = single_wheel_state(0.092, 0.02, 0.3, 0.0, SlipDefinition::kLongitudinal);
  s.velocity_m_s.y() = kNaN;
  EXPECT_STREQ(evaluate(c.params, c.options, s, &o).field, "velocity_m_s.y");
  s = single_wheel_state(0.092, 0.02, 0.3, 0.0, SlipDefinition::kLongitudinal);
  s.angular_velocity_rad_s.y() = -1.0;  // spinning backward while moving forward
  EXPECT_STREQ(evaluate(c.params, c.options, s, &o).field, "slip");
  expect_all_zero(o);
}

TEST(BadInput, EquilibriumReportsLoadProblems) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  EquilibriumResult r;
  for (double load : {0.0, -5.0, kNaN}) {
    const Status st = solve_equilibrium(c.params, c.options, load, 0.3, 0.0, {}, &r);
    EXPECT_EQ(st.code, StatusCode::kInvalidInput);
    EXPECT_STREQ(st.field, "load_N");
  }
  const Status heavy = solve_equilibrium(c.params, c.options, 1e7, 0.3, 0.0, {}, &r);
  EXPECT_EQ(heavy.code, StatusCode::kCannotCarryLoad);
  EXPECT_STREQ(heavy.field, "load_N");
  EXPECT_EQ(heavy.value, 1e7);
  EquilibriumSettings tight;
  tight.max_evaluations = 3;
  EXPECT_EQ(solve_equilibrium(c.params, c.options, 64.68, 0.3, 0.0, tight, &r).code, StatusCode::kNotConverged);
  // Issue 14, item 12: ok means F_z = W within tolerance.  A soil this stiff
  // jumps past W within the finest sinkage step, and was called ok.
  ModelConfig stiff = c;
  stiff.params[Param::kCohesion] = 1e15;
  const Status st = solve_equilibrium(stiff.params, stiff.options, 64.68, 0.3, 0.0, {}, &r);
  if (st.ok()) {
    EXPECT_NEAR(r.output.wrench.force_N.z(), 64.68, EquilibriumSettings{}.accept_tolerance * 64.68);
  } else {
    EXPECT_EQ(st.code, StatusCode::kNotConverged);
    EXPECT_STREQ(st.field, "load_N");
  }
}

TEST(BadInput, UnsupportedGridIsNamed) {
  ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  c.options.grid = {5, 3};
  WheelOutput<double> o;
  EXPECT_STREQ(evaluate_at_sinkage(c.params, c.options, 0.02, 0.3, 0.0, &o).field, "model.grid");
}

TEST(BadInput, ExtremeButValidInputsGiveFiniteWrenches) {
  for (const auto& pc : test::paper_cases()) {
    const double r = pc.config.params.radius_m();
    for (double h : {0.0, 1e-14, 1e-9, 0.5 * r, 0.999 * r}) {
      for (double s : {-1.0, -1e-12, 0.0, 1e-12, 1.0}) {
        for (double beta : {0.0, 89.0, -89.0}) {
          WheelOutput<double> o;
          const Status st = evaluate_at_sinkage(pc.config.params, pc.config.options, h, s, beta * kDegToRad, &o);
          ASSERT_TRUE(st.ok()) << pc.name << " h=" << h << " s=" << s << " " << st.field << " " << st.reason;
          for (int i = 0; i < 3; ++i) {
            EXPECT_TRUE(std::isfinite(o.wrench.force_N[i]) && std::isfinite(o.wrench.moment_Nm[i]));
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace wtim
