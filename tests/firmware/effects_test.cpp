// Effect modules: each is declared completely, switches on only when asked,
// reduces to the base model at its neutral parameters, and acts where it says.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "paper_cases.h"
#include "wtim/measurement.h"

namespace wtim {
namespace {

TEST(Effects, EveryRegisteredEffectIsFullyDeclared) {
  std::set<std::string> names;
  RegisteredEffects::for_each([&](auto effect, int index, int offset) {
    using E = decltype(effect);
    const std::string name = E::kName;
    EXPECT_TRUE(names.insert(name).second) << "duplicate " << name;
    EXPECT_GT(std::string(E::kDescription).size(), 10u) << name;
    EXPECT_GT(std::string(E::kSource).size(), 5u) << name;
    EXPECT_EQ(effect_index<E>(), index);
    for (std::size_t k = 0; k < E::kParams.size(); ++k) {
      const EffectParam& q = E::kParams[k];
      EXPECT_EQ(std::string(q.path).rfind("effects." + name + ".", 0), 0u) << q.path;
      EXPECT_TRUE(q.bounds.contains(q.default_si)) << q.path;
      EXPECT_GT(q.prior.floor_si, 0.0) << q.path;
      Param id;
      ASSERT_TRUE(find_param(q.path, &id)) << q.path;
      EXPECT_EQ(static_cast<int>(id), kNumCoreParams + offset + static_cast<int>(k));
      EXPECT_EQ(effect_param<E>(static_cast<int>(k)), id);
    }
  });
  EXPECT_EQ(static_cast<int>(names.size()), RegisteredEffects::kCount);
}

WheelOutput<double> at(const ModelConfig& c, double h, double s, double beta_deg) {
  WheelOutput<double> o;
  const Status st = evaluate_at_sinkage(c.params, c.options, h, s, beta_deg * kDegToRad, &o);
  EXPECT_TRUE(st.ok()) << st.field << " " << st.reason;
  return o;
}

ModelConfig with_effect_defaults() {
  ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  return c;
}

TEST(Effects, NeutralParametersGiveTheBaseModelExactly) {
  const ModelConfig base = with_effect_defaults();
  ModelConfig on = base;
  on.options.enable<SlipSinkage>();         // n1 = 0 by default
  on.options.enable<DrivetrainFriction>();  // T_c = b_v = 0 by default
  on.options.enable<FrontBulldozing>();
  on.params[effect_param<FrontBulldozing>(0)] = 0.0;  // scale 0
  for (double s : {-0.5, 0.0, 0.4}) {
    const WheelOutput<double> a = at(base, 0.02, s, 6.0), b = at(on, 0.02, s, 6.0);
    EXPECT_EQ(a.wrench.force_N, b.wrench.force_N);
    EXPECT_EQ(a.wrench.moment_Nm, b.wrench.moment_Nm);
    const ChannelPrediction<double> pa = predict_channels(base.params, base.options, a, 1.0);
    const ChannelPrediction<double> pb = predict_channels(on.params, on.options, b, 1.0);
    EXPECT_EQ(pa.torque_Nm, pb.torque_Nm);
  }
}

TEST(Effects, SlipSinkageDigsASlippingWheelDeeper) {
  const ModelConfig base = with_effect_defaults();
  ModelConfig on = base;
  on.options.enable<SlipSinkage>();
  on.params[effect_param<SlipSinkage>(0)] = 0.3;
  EXPECT_EQ(test::equilibrium_sinkage(on, 64.68, 0.0, 0.0), test::equilibrium_sinkage(base, 64.68, 0.0, 0.0));
  for (double s : {0.2, 0.5, 0.8}) {
    EXPECT_GT(test::equilibrium_sinkage(on, 64.68, s, 0.0), test::equilibrium_sinkage(base, 64.68, s, 0.0)) << s;
  }
}

TEST(Effects, FrontBulldozingCostsDrawbarPullButNoTorqueAndScalesLinearly) {
  const ModelConfig base = with_effect_defaults();
  ModelConfig on = base;
  on.options.enable<FrontBulldozing>();
  const WheelOutput<double> a = at(base, 0.02, 0.3, 0.0), b = at(on, 0.02, 0.3, 0.0);
  const double loss = a.wrench.force_N.x() - b.wrench.force_N.x();
  EXPECT_GT(loss, 0.0);
  EXPECT_EQ(a.wrench.force_N.z(), b.wrench.force_N.z());
  EXPECT_EQ(a.torque_Nm(), b.torque_Nm());
  on.params[effect_param<FrontBulldozing>(0)] = 2.5;
  EXPECT_NEAR(a.wrench.force_N.x() - at(on, 0.02, 0.3, 0.0).wrench.force_N.x(), 2.5 * loss, 1e-12 * std::abs(loss));
  // Bekker's form grows faster than linearly with sinkage (the h^2 term).
  on.params[effect_param<FrontBulldozing>(0)] = 1.0;
  const double loss2 = at(base, 0.04, 0.3, 0.0).wrench.force_N.x() - at(on, 0.04, 0.3, 0.0).wrench.force_N.x();
  EXPECT_GT(loss2, 2.0 * loss);
}

TEST(Effects, DrivetrainFrictionChangesOnlyTheTorqueChannel) {
  ModelConfig on = with_effect_defaults();
  on.options.enable<DrivetrainFriction>();
  on.params[effect_param<DrivetrainFriction>(0)] = 0.4;
  on.params[effect_param<DrivetrainFriction>(1)] = 0.05;
  const WheelOutput<double> o = at(on, 0.02, 0.3, 4.0);
  for (double omega : {-2.0, 0.0, 3.0}) {
    const ChannelPrediction<double> m = predict_channels(on.params, on.options, o, omega);
    const double sgn = omega > 0 ? 1.0 : (omega < 0 ? -1.0 : 0.0);
    EXPECT_DOUBLE_EQ(m.torque_Nm, o.torque_Nm() + 0.4 * sgn + 0.05 * omega);
    EXPECT_EQ(m.drawbar_N, o.wrench.force_N.x());
    EXPECT_EQ(m.lateral_N, o.wrench.force_N.y());
    EXPECT_EQ(m.sinkage_m, o.sinkage_m);
  }
}

TEST(Effects, OutOfBoundsParameterIsNamedOnlyWhenTheEffectIsOn) {
  ModelConfig c = with_effect_defaults();
  c.params[effect_param<SlipSinkage>(0)] = 5.0;
  WheelOutput<double> o;
  EXPECT_TRUE(evaluate_at_sinkage(c.params, c.options, 0.02, 0.3, 0.0, &o).ok());
  c.options.enable<SlipSinkage>();
  const Status st = evaluate_at_sinkage(c.params, c.options, 0.02, 0.3, 0.0, &o);
  EXPECT_EQ(st.code, StatusCode::kInvalidParameter);
  EXPECT_STREQ(st.field, "effects.slip_sinkage.n1");
}

TEST(Effects, ConfigTablesSwitchEffectsOn) {
  const std::string base = std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml";
  std::ifstream in(base);
  std::stringstream text;
  text << in.rdbuf();
  const auto parse = [](const std::string& t) {
    const ConfigReader r = ConfigReader::from_string(t, "effects.toml");
    ModelConfig c = read_model_config(r);
    r.reject_unknown();
    return c;
  };
  const ModelConfig c = parse(text.str() + "\n[effects.slip_sinkage]\nn1 = 0.1\n[effects.front_bulldozing]\n");
  EXPECT_TRUE(c.options.enabled<SlipSinkage>());
  EXPECT_TRUE(c.options.enabled<FrontBulldozing>());
  EXPECT_FALSE(c.options.enabled<DrivetrainFriction>());
  EXPECT_EQ(c.params[effect_param<SlipSinkage>(0)], 0.1);
  EXPECT_EQ(c.params[effect_param<FrontBulldozing>(0)], FrontBulldozing::kParams[0].default_si);
  const auto error = [&](const std::string& extra) {
    try {
      parse(text.str() + extra);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("\n[effects.slip_sinkage]\nn9 = 0.1\n").find("'effects.slip_sinkage.n9'"), std::string::npos);
  EXPECT_NE(error("\n[effects.mud]\n").find("drivetrain_friction"), std::string::npos);
  EXPECT_NE(error("\n[effects.grousers]\n").find("wheel.grouser_height > 0"), std::string::npos);
  EXPECT_NE(error("\n[effects.slip_sinkage]\nn1 = 7\n").find("'effects.slip_sinkage.n1'"), std::string::npos);
}

}  // namespace
}  // namespace wtim
