#include "wtim/lab/catalogue.h"

#include <algorithm>
#include <stdexcept>

namespace wtim::lab {

namespace {

/// Start value of a parameter the config leaves at 0: a typical value of the literature.
void start_if_unset(ModelConfig* m, Param id, double value) {
  if (!((*m).params[id] > 0.0)) m->params[id] = value;
}

/// After `enable` (lugs on the configured rim): lugs of `fraction` of the
/// rim instead, still on it.
void set_lugs_on_rim(ModelConfig* m, double fraction) {
  const double rim = m->params.radius_m() - m->params[Param::kGrouserHeight];
  m->params[Param::kGrouserHeight] = fraction * rim;
  m->params[Param::kRadius] = rim + m->params[Param::kGrouserHeight];
}

std::vector<LabEffect> paper_effects() {
  std::vector<LabEffect> out;
  out.push_back(LabEffect{
      "grousers", "contact_geometry", "wheel.grouser_height > 0",
      "lugged-wheel stresses: grouser-tip shear radius, soil trapped between lugs and lug-face thrust (eq 28-33)",
      "Ding et al., the WTIM paper, eq 28-33",
      // The radius is freed with the lugs (issue 15, item 6): the model's r is
      // the lug-tip radius, and a config without lugs states the rim.  Kept
      // at the configured value, lugs could only grow inward from it, and
      // data from a lugged wheel whose rim the config states stayed 8x the
      // noise after the "right" recommendation.
      {Param::kGrouserHeight, Param::kGrouserAreaRatio, Param::kRadius},
      {},
      [](const ModelConfig& m) { return m.params.has_grousers(); },
      [](ModelConfig* m) {
        // Lugs of 5 % of the configured radius, on it as the rim: tip = rim + h_g.
        m->params[Param::kGrouserHeight] = 0.05 * m->params.radius_m();
        m->params[Param::kRadius] += m->params[Param::kGrouserHeight];
        start_if_unset(m, Param::kGrouserAreaRatio, 0.1);
      },
      {[](ModelConfig* m) { set_lugs_on_rim(m, 0.1); },
       [](ModelConfig* m) {
         set_lugs_on_rim(m, 0.1);
         m->params[Param::kGrouserAreaRatio] = 0.3;
       },
       [](ModelConfig* m) {  // the configured radius as the tip radius (the lugs within it)
         m->params[Param::kRadius] -= m->params[Param::kGrouserHeight];
       }}});
  out.push_back(LabEffect{
      "sidewalls", "wrench", "wheel.sidewalls = true",
      "side-surface bulldozing and shear on the wheel's side faces at a slip angle (eq 37-42)",
      "the WTIM paper, eq 37-42", {}, {},
      [](const ModelConfig& m) { return m.options.sidewalls; },
      [](ModelConfig* m) { m->options.sidewalls = true; },
      {}});
  out.push_back(LabEffect{
      "wong_shear", "shear_stress", "model.shear = \"wong\"",
      "Wong's hump shear law with a peak at K_w and residual ratio K_r, instead of Janosi's (eq 24)",
      "Wong, Theory of Ground Vehicles; the WTIM paper, eq 24",
      {Param::kResidualShearRatio, Param::kPeakShearDisplacement},
      {Param::kShearModulus},
      [](const ModelConfig& m) { return m.options.shear == ShearLaw::kWong; },
      [](ModelConfig* m) {
        m->options.shear = ShearLaw::kWong;
        start_if_unset(m, Param::kResidualShearRatio, 0.8);
        start_if_unset(m, Param::kPeakShearDisplacement, std::max(2e-3, m->params.shear_modulus_m()));
      },
      {}});
  out.push_back(LabEffect{
      "anisotropic_shear", "shear_stress", "model.shear_direction = \"anisotropic\"",
      "separate tangential and lateral shear moduli K_t and K_l (eq 26-27)", "the WTIM paper, eq 26-27",
      {Param::kShearModulusTangential, Param::kShearModulusLateral},
      {Param::kShearModulus},
      [](const ModelConfig& m) { return m.options.shear_direction == ShearDirection::kAnisotropic; },
      [](ModelConfig* m) {
        m->options.shear_direction = ShearDirection::kAnisotropic;
        const double K = std::max(2e-3, m->params.shear_modulus_m());
        start_if_unset(m, Param::kShearModulusTangential, K);
        start_if_unset(m, Param::kShearModulusLateral, K);
      },
      {}});
  return out;
}

std::vector<LabEffect> build_catalogue() {
  std::vector<LabEffect> out = paper_effects();
  RegisteredEffects::for_each([&out](auto effect, int /*index*/, int /*offset*/) {
    using E = decltype(effect);
    LabEffect e;
    e.name = E::kName;
    e.acts_on = acts_on_name(E::kActsOn);
    e.switched_by = std::string("[effects.") + E::kName + "]";
    e.description = E::kDescription;
    e.source = E::kSource;
    for (int k = 0; k < static_cast<int>(E::kParams.size()); ++k) e.params.push_back(effect_param<E>(k));
    e.is_enabled = [](const ModelConfig& m) { return m.options.enabled<E>(); };
    e.enable = [](ModelConfig* m) {
      m->options.enable<E>();
      for (int k = 0; k < static_cast<int>(E::kParams.size()); ++k) {
        m->params[effect_param<E>(k)] = E::kParams[static_cast<std::size_t>(k)].default_si;
      }
    };
    // A second start half a prior sigma from the default, inside the bounds:
    // from the default alone a fit can stall where another parameter hits a
    // bound (c = 0) before the effect's parameter moves.
    e.alternative_starts.push_back([](ModelConfig* m) {
      for (int k = 0; k < static_cast<int>(E::kParams.size()); ++k) {
        const EffectParam& d = E::kParams[static_cast<std::size_t>(k)];
        m->params[effect_param<E>(k)] = std::min(d.bounds.upper, d.default_si + 0.5 * d.prior.floor_si);
      }
    });
    out.push_back(std::move(e));
  });
  return out;
}

}  // namespace

const std::vector<LabEffect>& effect_catalogue() {
  static const std::vector<LabEffect> catalogue = build_catalogue();
  return catalogue;
}

const LabEffect* find_effect(const std::string& name) {
  for (const LabEffect& e : effect_catalogue()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

estimator::FreeParameters candidate_free(const estimator::FreeParameters& base, const LabEffect& effect) {
  std::vector<Param> ids;
  for (Param p : base.ids()) {
    if (std::find(effect.replaces.begin(), effect.replaces.end(), p) == effect.replaces.end()) ids.push_back(p);
  }
  for (Param p : effect.params) {
    if (std::find(ids.begin(), ids.end(), p) == ids.end()) ids.push_back(p);
  }
  if (static_cast<int>(ids.size()) > estimator::kMaxFreeParams) {
    throw std::invalid_argument("effect '" + effect.name + "' needs " + std::to_string(ids.size()) +
                                " free parameters, more than " + std::to_string(estimator::kMaxFreeParams));
  }
  return estimator::FreeParameters::of(ids);
}

}  // namespace wtim::lab
