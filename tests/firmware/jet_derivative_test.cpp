// The model on ceres::Jet: derivatives equal finite differences for every
// parameter (and the sinkage, which the fit frees per sample), and stay
// finite at the model's singular points.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include "paper_cases.h"

namespace wtim {
namespace {

constexpr int kDim = kNumParams + 1;  // every parameter, then the sinkage
using Jet = ceres::Jet<double, kDim>;
constexpr int kSinkageIndex = kNumParams;

/// Relative step of the central differences; their truncation error is
/// O(step^2) and their rounding error O(eps / step), both below the tolerance.
constexpr double kFdStep = 1e-6;
constexpr double kFdTolerance = 2e-5;  ///< relative to |F| times the parameter scale

struct Point {
  double sinkage_m, slip, beta_deg;
};

Params<Jet> seeded(const Params<double>& p) {
  Params<Jet> out = p.cast<Jet>();
  for (int i = 0; i < kNumParams; ++i) out.values[i].v[i] = 1.0;
  return out;
}

Eigen::Matrix<double, 6, 1> wrench_of(const ModelConfig& c, const Params<double>& p, const Point& pt) {
  WheelOutput<double> o;
  const Status st = evaluate_at_sinkage(p, c.options, pt.sinkage_m, pt.slip, pt.beta_deg * kDegToRad, &o);
  EXPECT_TRUE(st.ok()) << st.field << " " << st.reason;
  Eigen::Matrix<double, 6, 1> v;
  v << o.wrench.force_N, o.wrench.moment_Nm;
  return v;
}

void expect_jet_matches_finite_differences(const ModelConfig& c, const Point& pt, const std::string& name) {
  Jet h(pt.sinkage_m, kSinkageIndex);
  WheelOutput<Jet> oj;
  ASSERT_TRUE(
      evaluate_at_sinkage(seeded(c.params), c.options, h, Jet(pt.slip), Jet(pt.beta_deg * kDegToRad), &oj).ok());
  const Eigen::Matrix<double, 6, 1> base = wrench_of(c, c.params, pt);
  const double scale = base.head<3>().norm() + base.tail<3>().norm() / c.params.radius_m();
  for (int i = 0; i <= kNumParams; ++i) {
    const bool sinkage = i == kSinkageIndex;
    const double value = sinkage ? pt.sinkage_m : c.params.values[i];
    if (value == 0.0) continue;  // a switched-off term: its parameter is not identifiable here
    const double step = kFdStep * std::abs(value);
    Eigen::Matrix<double, 6, 1> plus, minus;
    if (sinkage) {
      plus = wrench_of(c, c.params, {pt.sinkage_m + step, pt.slip, pt.beta_deg});
      minus = wrench_of(c, c.params, {pt.sinkage_m - step, pt.slip, pt.beta_deg});
    } else {
      Params<double> pp = c.params, pm = c.params;
      pp.values[i] += step;
      pm.values[i] -= step;
      plus = wrench_of(c, pp, pt);
      minus = wrench_of(c, pm, pt);
    }
    const Eigen::Matrix<double, 6, 1> fd = (plus - minus) / (2 * step);
    for (int k = 0; k < 6; ++k) {
      const Jet& w = k < 3 ? oj.wrench.force_N[k] : oj.wrench.moment_Nm[k - 3];
      const double moment_scale = k < 3 ? 1.0 : c.params.radius_m();
      EXPECT_NEAR(w.v[i] * std::abs(value), fd[k] * std::abs(value), kFdTolerance * scale * moment_scale)
          << name << " d(component " << k << ")/d(" << (sinkage ? "sinkage_m" : kParamInfo[i].path)
          << ") at s=" << pt.slip << " beta=" << pt.beta_deg;
    }
  }
}

TEST(JetDerivatives, EqualFiniteDifferencesForEveryParameter) {
  for (const auto& pc : test::paper_cases()) {
    const double r = pc.config.params.radius_m();
    // Away from the kinks of the contact itself (h_f = h_g makes theta_fca appear).
    for (const Point& pt : {Point{0.17 * r, 0.3, 8.0}, Point{0.12 * r, -0.4, 0.0}, Point{0.2 * r, -0.5, 6.0},
                            Point{0.13 * r, 0.7, 15.0}}) {
      expect_jet_matches_finite_differences(pc.config, pt, pc.name);
    }
  }
}

TEST(JetDerivatives, EqualFiniteDifferencesWithSidewallsAndAnisotropy) {
  ModelConfig c = test::paper_config("table4_fjs1_wheel_b.toml");
  c.options.sidewalls = true;
  expect_jet_matches_finite_differences(c, {0.02, 0.3, 10.0}, "sidewalls");
  c.options.shear_direction = ShearDirection::kAnisotropic;
  c.params[Param::kShearModulusTangential] = 0.02;
  c.params[Param::kShearModulusLateral] = 0.035;
  expect_jet_matches_finite_differences(c, {0.02, 0.3, 10.0}, "anisotropic");
  expect_jet_matches_finite_differences(c, {0.02, -0.3, 10.0}, "anisotropic skid");
  ModelConfig effects = test::paper_config("table2_sand_hg10mm.toml");
  effects.options.enable<SlipSinkage>();
  effects.options.enable<FrontBulldozing>();
  effects.params[effect_param<SlipSinkage>(0)] = 0.2;
  expect_jet_matches_finite_differences(effects, {0.02, 0.4, 6.0}, "effects");
  ModelConfig hooks = test::paper_config("table4_fjs1_wheel_a.toml");
  hooks.options.enable<Rut>();                      // contact geometry
  hooks.options.enable<RimFriction>();              // shear stress
  hooks.params[effect_param<Rut>(0)] = 0.004;
  hooks.params[effect_param<RimFriction>(0)] = 22.0 * kDegToRad;
  expect_jet_matches_finite_differences(hooks, {0.024, 0.3, 6.0}, "rut and rim friction");
  ModelConfig rut = test::paper_config("table4_fjs1_wheel_a.toml");
  rut.options.exit_angle = ExitAngleLaw::kRutRatio;
  rut.params[Param::kRutLambda0] = 0.3;
  rut.params[Param::kRutLambda1] = 0.1;
  expect_jet_matches_finite_differences(rut, {0.02, 0.3, 5.0}, "rut ratio");
}

bool all_finite(const WheelOutput<Jet>& o) {
  for (int k = 0; k < 3; ++k) {
    for (const Jet* j : {&o.wrench.force_N[k], &o.wrench.moment_Nm[k]}) {
      if (!std::isfinite(j->a) || !j->v.allFinite()) return false;
    }
  }
  return true;
}

WheelOutput<Jet> jet_at(const ModelConfig& c, double h, double slip, double beta_deg) {
  WheelOutput<Jet> o;
  const Status st =
      evaluate_at_sinkage(seeded(c.params), c.options, Jet(h, kSinkageIndex), Jet(slip), Jet(beta_deg * kDegToRad), &o);
  EXPECT_TRUE(st.ok()) << st.field << " " << st.reason;
  return o;
}

TEST(JetDerivatives, StayFiniteAtTheSingularPoints) {
  const ModelConfig a = test::paper_config("table4_fjs1_wheel_a.toml");
  const ModelConfig b = test::paper_config("table4_fjs1_wheel_b.toml");
  const ModelConfig ugv = test::paper_config("table6_ugv_clay.toml");  // n = 0.5
  const double h_g = b.params.grouser_height_m();
  // sinkage -> 0 (acos at 1, eq 11)
  EXPECT_TRUE(all_finite(jet_at(a, 0.0, 0.3, 5.0)));
  EXPECT_TRUE(all_finite(jet_at(a, 1e-13, 0.3, 5.0)));
  // h_f -> h_g (eq 29)
  for (double h : {h_g, std::nextafter(h_g, 0.0), std::nextafter(h_g, 1.0)}) {
    EXPECT_TRUE(all_finite(jet_at(b, h, 0.3, 5.0))) << h;
  }
  // a zero base of pow with n < 1 (eq 16 at theta_f)
  for (double h : {1e-6, 0.01, 0.05}) EXPECT_TRUE(all_finite(jet_at(ugv, h, 0.2, 0.0))) << h;
  // zero shear velocity and a locked wheel
  for (double s : {0.0, -1.0, 1.0}) EXPECT_TRUE(all_finite(jet_at(a, 0.02, s, 0.0))) << s;
}

TEST(JetDerivatives, PointStressIsFiniteAtZeroShearDisplacementAndVelocity) {
  const ModelConfig a = test::paper_config("table4_fjs1_wheel_a.toml");
  const Params<Jet> p = seeded(a.params);
  // s = 0, beta = 0: the shear velocity is zero at theta = 0; j = 0 at theta_f.
  const ContactState<Jet> s =
      single_wheel_state(p.radius_m(), Jet(0.02, kSinkageIndex), Jet(0.0), Jet(0.0), SlipDefinition::kLongitudinal);
  const StressLaw<Jet> law = make_stress_law(p, a.options, Jet(0.1), Jet(0.0));
  const SectionGeometry<Jet> g = section_geometry(p, a.options, s, Jet(0.0), Jet(0.0));
  const SectionMotion<Jet> m = section_motion(s, Jet(0.0));
  for (const Jet& theta : {Jet(0.0), g.theta_f_rad}) {
    const SurfaceStress<Jet> st = cylinder_stress(law, g, m, p.radius_m(), make_angle(theta));
    for (const Jet* x : {&st.normal_Pa, &st.tangential_Pa, &st.lateral_Pa}) {
      EXPECT_TRUE(std::isfinite(x->a) && x->v.allFinite()) << "theta=" << theta.a;
    }
  }
}

}  // namespace
}  // namespace wtim
