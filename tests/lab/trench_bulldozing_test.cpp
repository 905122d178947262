// The trench_bulldozing effect module: it is neutral where it should be (no
// slip angle, scale 0), mirrors with the slip angle, grows toward 90 deg as
// sin(beta)|sin(beta)| and with sinkage, is linear in its scale, has Jet
// derivatives equal to central differences (allocations: trench_bulldozing_alloc_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include <ceres/jet.h>

#include "wtim/config/model_config.h"
#include "wtim/evaluator.h"

namespace wtim {
namespace {

constexpr double kRelTol = 1e-12;    ///< rounding in sums of a few dozen terms
constexpr double kFdRelStep = 1e-6;  ///< central-difference step, relative
constexpr double kFdRelTol = 1e-5;   ///< central differences vs Jet, relative to the force scale

ModelConfig cmu() { return load_model_config(std::string(WTIM_SOURCE_DIR) + "/lab/examples/cmu_k10mini_smooth.toml"); }

ModelConfig with_trench(double scale) {
  ModelConfig c = cmu();
  c.options.enable<TrenchBulldozing>();
  c.params[effect_param<TrenchBulldozing>(0)] = scale;
  return c;
}

Wrench<double> at(const ModelConfig& c, double h, double s, double beta_deg) {
  WheelOutput<double> o;
  const Status st = evaluate_at_sinkage(c.params, c.options, h, s, beta_deg * kDegToRad, &o);
  EXPECT_TRUE(st.ok()) << st.field << " " << st.reason;
  return o.wrench;
}

/// The effect's share of the wrench: with it minus without it.
Wrench<double> trench_part(double scale, double h, double s, double beta_deg) {
  const Wrench<double> on = at(with_trench(scale), h, s, beta_deg), off = at(cmu(), h, s, beta_deg);
  return Wrench<double>{on.force_N - off.force_N, on.moment_Nm - off.moment_Nm};
}

TEST(TrenchBulldozing, NeutralWithoutSlipAngleOrAtScaleZero) {
  for (double s : {-0.5, 0.0, 0.4}) {
    EXPECT_EQ(trench_part(1.0, 0.02, s, 0.0).force_N.norm(), 0.0) << s;
    EXPECT_EQ(trench_part(0.0, 0.02, s, 60.0).force_N.norm(), 0.0) << s;
  }
}

TEST(TrenchBulldozing, ActsLaterallyMirrorsWithBetaAndScalesLinearly) {
  const Wrench<double> w = trench_part(1.0, 0.02, 0.3, 60.0);
  EXPECT_GT(w.force_N.y(), 0.0);  // resists the motion toward -y (beta > 0)
  EXPECT_EQ(w.force_N.x(), 0.0);
  EXPECT_EQ(w.force_N.z(), 0.0);
  const Wrench<double> m = trench_part(1.0, 0.02, 0.3, -60.0);
  EXPECT_NEAR(m.force_N.y(), -w.force_N.y(), kRelTol * w.force_N.y());
  EXPECT_NEAR(trench_part(2.5, 0.02, 0.3, 60.0).force_N.y(), 2.5 * w.force_N.y(), kRelTol * w.force_N.y());
}

TEST(TrenchBulldozing, GrowsAsSinBetaAbsSinBetaAndWithSinkage) {
  ASSERT_EQ(cmu().options.slip_definition, SlipDefinition::kTotalSpeed);  // same slip, same geometry at every beta
  const double f90 = trench_part(1.0, 0.02, 0.2, 90.0).force_N.y();
  for (double beta : {15.0, 30.0, 45.0, 75.0}) {
    const double sb = std::sin(beta * kDegToRad);
    // Same sinkage, same slip: the geometry is the same, only the angle factor changes.
    EXPECT_NEAR(trench_part(1.0, 0.02, 0.2, beta).force_N.y(), sb * sb * f90, 1e-9 * f90) << beta;
  }
  EXPECT_GT(trench_part(1.0, 0.04, 0.2, 90.0).force_N.y(), 2.0 * f90);  // the h^2 term
}

TEST(TrenchBulldozing, JetDerivativesEqualCentralDifferences) {
  using Jet = ceres::Jet<double, 2>;
  const ModelConfig c = with_trench(1.3);
  const double h = 0.025, s = 0.3, beta = 70.0 * kDegToRad;
  const Param scale = effect_param<TrenchBulldozing>(0);
  Params<Jet> pj;
  for (int i = 0; i < kNumParams; ++i) pj.values[i] = Jet(c.params.values[i]);
  pj[Param::kFrictionAngle].v[0] = 1.0;
  pj[scale].v[1] = 1.0;
  WheelOutput<Jet> oj;
  ASSERT_TRUE(evaluate_at_sinkage(pj, c.options, Jet(h), Jet(s), Jet(beta), &oj).ok());
  const double fy = at(c, h, s, 70.0).force_N.y();
  int k = 0;
  for (Param id : {Param::kFrictionAngle, scale}) {
    ModelConfig plus = c, minus = c;
    const double step = kFdRelStep * std::abs(c.params[id]);
    plus.params[id] += step;
    minus.params[id] -= step;
    const double fd = (at(plus, h, s, 70.0).force_N.y() - at(minus, h, s, 70.0).force_N.y()) / (2 * step);
    EXPECT_NEAR(oj.wrench.force_N.y().v[k] * c.params[id], fd * c.params[id], kFdRelTol * std::abs(fy))
        << param_info(id).path;
    ++k;
  }
}

}  // namespace
}  // namespace wtim
