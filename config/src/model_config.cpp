#include "wtim/config/model_config.h"

#include "wtim/config/hardware_facts.h"

#include <algorithm>
#include <sstream>

#include "wtim/status.h"
#include "wtim/validate.h"

namespace wtim {

namespace {

void set_from_config(const ConfigReader& r, Params<double>* p, Param id, bool required, double fallback = 0.0) {
  const ParamInfo& info = param_info(id);
  const double v = required ? r.number(info.path) : r.number_or(info.path, fallback);
  (*p)[id] = v * info.config_to_si;
}

void read_soil(const ConfigReader& r, const ModelOptions& opt, Params<double>* p) {
  set_from_config(r, p, Param::kCohesion, true);
  set_from_config(r, p, Param::kFrictionAngle, true);
  set_from_config(r, p, Param::kSinkageExponent, true);
  set_from_config(r, p, Param::kUnitWeight, true);
  const bool bekker = opt.pressure == PressureLaw::kBekker;
  set_from_config(r, p, Param::kKc, bekker);
  set_from_config(r, p, Param::kKphi, bekker);
  set_from_config(r, p, Param::kKcReece, !bekker);
  set_from_config(r, p, Param::kKphiReece, !bekker);
  const bool wong = opt.shear == ShearLaw::kWong;
  const bool aniso = opt.shear_direction == ShearDirection::kAnisotropic;
  set_from_config(r, p, Param::kShearModulus, !wong && (!aniso || opt.sidewalls));
  set_from_config(r, p, Param::kResidualShearRatio, wong);
  set_from_config(r, p, Param::kPeakShearDisplacement, wong && (!aniso || opt.sidewalls));
  set_from_config(r, p, Param::kShearModulusTangential, !wong && aniso);
  set_from_config(r, p, Param::kShearModulusLateral, !wong && aniso);
  // Anisotropic Wong: per-direction K_w, defaulting to the isotropic one.
  const double k_w = (*p)[Param::kPeakShearDisplacement];
  set_from_config(r, p, Param::kPeakShearDisplacementTangential, false, k_w);
  set_from_config(r, p, Param::kPeakShearDisplacementLateral, false, k_w);
  if (wong && aniso && !(k_w > 0.0) &&
      !(r.has("soil.peak_shear_displacement_tangential") && r.has("soil.peak_shear_displacement_lateral"))) {
    throw ConfigError(r.source() +
                      ": key 'soil.peak_shear_displacement' (or both _tangential and _lateral) is required "
                      "for shear = \"wong\" with shear_direction = \"anisotropic\"");
  }
}

void read_wheel(const ConfigReader& r, Params<double>* p, ModelOptions* opt) {
  set_from_config(r, p, Param::kRadius, true);
  set_from_config(r, p, Param::kWidth, true);
  set_from_config(r, p, Param::kGrouserHeight, false);
  set_from_config(r, p, Param::kGrouserAreaRatio, false);
  opt->sidewalls = r.boolean_or("wheel.sidewalls", false);
}

void read_coefficients(const ConfigReader& r, Params<double>* p, ModelOptions* opt) {
  const auto theta_m = r.optional_numbers<2>("model.theta_m");
  if (!theta_m) throw ConfigError(r.source() + ": key 'model.theta_m' is required but missing (a0, a1 of eq 19)");
  (*p)[Param::kThetaMA0] = (*theta_m)[0];
  (*p)[Param::kThetaMA1] = (*theta_m)[1];
  const auto theta_r = r.optional_numbers<2>("model.theta_r");
  const auto rut = r.optional_numbers<2>("model.rut_ratio");
  if (theta_r.has_value() == rut.has_value()) {
    throw ConfigError(r.source() +
                      ": exactly one of 'model.theta_r' (b0, b1 of eq 32) and 'model.rut_ratio' "
                      "(lambda0, lambda1 of eq 31) is required");
  }
  if (theta_r) {
    opt->exit_angle = ExitAngleLaw::kLinearInSlip;
    (*p)[Param::kExitB0] = (*theta_r)[0];
    (*p)[Param::kExitB1] = (*theta_r)[1];
  } else {
    opt->exit_angle = ExitAngleLaw::kRutRatio;
    (*p)[Param::kRutLambda0] = (*rut)[0];
    (*p)[Param::kRutLambda1] = (*rut)[1];
  }
}

void read_options(const ConfigReader& r, ModelOptions* opt) {
  opt->pressure = r.choice_or("model.pressure", {"bekker", "reece"}, "bekker") == "reece" ? PressureLaw::kReece
                                                                                          : PressureLaw::kBekker;
  opt->shear = r.choice_or("model.shear", {"janosi", "wong"}, "janosi") == "wong" ? ShearLaw::kWong : ShearLaw::kJanosi;
  opt->shear_direction =
      r.choice_or("model.shear_direction", {"isotropic", "anisotropic"}, "isotropic") == "anisotropic"
          ? ShearDirection::kAnisotropic
          : ShearDirection::kIsotropic;
  opt->slip_definition =
      r.choice_or("model.slip_definition", {"longitudinal", "total_speed"}, "longitudinal") == "total_speed"
          ? SlipDefinition::kTotalSpeed
          : SlipDefinition::kLongitudinal;
  if (const auto grid = r.optional_numbers<2>("model.grid")) {
    // Matched as doubles: casting an out-of-range value such as 1e300 to int
    // first would be undefined behaviour (found by fuzz_model_config).
    const auto match = std::find_if(kSupportedGrids.begin(), kSupportedGrids.end(), [&](const GridSize& g) {
      return g.theta_nodes == (*grid)[0] && g.y_nodes == (*grid)[1];
    });
    if (match == kSupportedGrids.end()) {
      std::ostringstream os;
      os << r.source() << ": key 'model.grid' must be one of [4, 2], [8, 4], [12, 6], [16, 8], [32, 16], got ["
         << (*grid)[0] << ", " << (*grid)[1] << "]";
      throw ConfigError(os.str());
    }
    opt->grid = *match;
  }
}

/// The paper's own effects are switched by keys of [wheel] and [model].
const char* paper_effect_switch(const std::string& name) {
  if (name == "grousers") return "wheel.grouser_height > 0";
  if (name == "sidewalls") return "wheel.sidewalls = true";
  if (name == "wong_shear") return "model.shear = \"wong\"";
  if (name == "anisotropic_shear") return "model.shear_direction = \"anisotropic\"";
  return nullptr;
}

/// Every effect parameter starts at its default, so that a config that
/// switches no effect still holds valid values.
void read_effects(const ConfigReader& r, Params<double>* p, ModelOptions* opt) {
  RegisteredEffects::for_each([&](auto effect, int /*index*/, int offset) {
    for (std::size_t k = 0; k < decltype(effect)::kParams.size(); ++k) {
      p->values[kNumCoreParams + offset + static_cast<int>(k)] = decltype(effect)::kParams[k].default_si;
    }
  });
  read_effect_tables(r, "", p, opt);
}

}  // namespace

void read_effect_tables(const ConfigReader& r, const std::string& prefix, Params<double>* p, ModelOptions* opt) {
  for (const std::string& name : r.table_keys(prefix + "effects")) {
    bool found = false;
    std::string known;
    RegisteredEffects::for_each([&](auto effect, int index, int offset) {
      using E = decltype(effect);
      known += std::string(known.empty() ? "" : ", ") + E::kName;
      if (name != E::kName) return;
      found = true;
      opt->effects |= 1u << index;
      for (std::size_t k = 0; k < E::kParams.size(); ++k) {
        const EffectParam& spec = E::kParams[k];
        p->values[kNumCoreParams + offset + static_cast<int>(k)] =
            r.number_or(prefix + spec.path, spec.default_si / spec.config_to_si) * spec.config_to_si;
      }
    });
    if (found) continue;
    const std::string key = prefix + "effects." + name;
    if (const char* sw = paper_effect_switch(name)) {
      throw ConfigError(r.source() + ": key '" + key + "': the paper's effect '" + name + "' is switched by " + sw +
                        ", not by an [effects] table");
    }
    throw ConfigError(r.source() + ": key '" + key + "' is not a registered effect (known: " + known + ")");
  }
}

double config_value(const Params<double>& p, Param id) { return p[id] / param_info(id).config_to_si; }

ModelConfig read_model_config(const ConfigReader& r) {
  ModelConfig c;
  read_options(r, &c.options);
  read_wheel(r, &c.params, &c.options);
  read_soil(r, c.options, &c.params);
  read_coefficients(r, &c.params, &c.options);
  read_effects(r, &c.params, &c.options);
  (void)read_hardware_facts(r);  // known keys for every tool; the lab acts on them
  const Status st = validate_params(c.params, c.options);
  if (!st.ok()) {
    std::ostringstream os;
    os << r.source() << ": key '" << st.field << "' = " << st.value << " " << st.reason;
    throw ConfigError(os.str());
  }
  return c;
}

ModelConfig load_model_config(const std::string& path) {
  const ConfigReader r = ConfigReader::from_file(path);
  ModelConfig c = read_model_config(r);
  r.reject_unknown();
  return c;
}

}  // namespace wtim
