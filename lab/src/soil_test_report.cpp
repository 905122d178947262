#include "wtim/lab/soil_test_report.h"

#include <algorithm>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "wtim/config/config_reader.h"

namespace wtim::lab {

namespace {
using nlohmann::json;

/// "soil.k_c" -> "k_c".
std::string soil_key(Param id) { return std::string(param_info(id).path).substr(std::string("soil.").size()); }

json estimate_json(const ParamEstimate& e, const char* test) {
  json j;
  j["value"] = e.value ? json(*e.value) : json(nullptr);
  j["std"] = e.std ? json(*e.std) : json(nullptr);
  j["identifiable"] = e.identifiable;
  j["test"] = test;
  if (!e.note.empty()) j["note"] = e.note;
  return j;
}

json quality_json(const FitQuality& q) {
  return {{"readings", q.readings},
          {"outlier_lines", q.outlier_lines},
          {"dof", q.dof},
          {"rms_Pa", q.rms_Pa},
          {"chi2_per_dof", q.chi2_per_dof},
          {"sigma_source", sigma_source_name(q.sigma)},
          {"converged", q.converged},
          {"solver_message", q.solver_message}};
}

template <typename Table>
json samples_json(const std::optional<Table>& t) {
  if (!t) return nullptr;
  json rejected = json::array();
  for (const RejectedRow& row : t->rejected) rejected.push_back({{"line", row.line}, {"reason", row.reason}});
  return {{"file", t->source},
          {"rows_read", t->rows.size()},
          {"rejected_rows", t->rejected.size()},
          {"rejected", rejected}};
}

json plate_json(const PlateSinkageFit& f) {
  json j;
  j["widths_m"] = f.widths_m;
  j["separable"] = f.separable;
  j["k_equivalent"] = {{"value", f.k_equivalent},
                       {"std", f.k_equivalent_std},
                       {"at_width_m", f.widths_m.front()},
                       {"meaning", "k_c / b + k_phi [N/m^(n+2)]"}};
  j["correlation_k_c_k_phi"] = f.correlation_kc_kphi;
  j["fit"] = quality_json(f.quality);
  return j;
}

json shear_json(const ShearTestFit& f) {
  json curves = json::array();
  for (const ShearCurve& c : f.curves) {
    curves.push_back({{"test", c.test},
                      {"normal_stress_Pa", c.normal_stress_Pa},
                      {"peak_shear_stress_Pa", c.peak_shear_stress_Pa},
                      {"peak_displacement_m", c.peak_displacement_m},
                      {"readings", c.readings}});
  }
  return {{"law", f.law == ShearLaw::kWong ? "wong" : "janosi"},
          {"curves", curves},
          {"mohr_coulomb_envelope",
           {{"soil.cohesion", estimate_json(f.envelope.cohesion, "shear")},
            {"soil.friction_angle_deg", estimate_json(f.envelope.friction_angle, "shear")},
            {"rms_Pa", f.envelope.rms_Pa},
            {"meaning", "peak shear stress of each curve against its normal stress, linear least squares"}}},
          {"fit", quality_json(f.quality)}};
}

bool wants_prior(const SoilTestReport& r, const ParamEstimate& e) {
  return e.identifiable && std::find(r.prior_params.begin(), r.prior_params.end(), e.id) != r.prior_params.end();
}

/// A plate parameter's prior sigma: the spread between trials when there is
/// one (what the next soil will differ by), else the fit's own.
double prior_std(const SoilTestReport& r, const ParamEstimate& e) {
  if (r.plate_spread) {
    if (e.id == Param::kKc) return r.plate_spread->k_c_std;
    if (e.id == Param::kKphi) return r.plate_spread->k_phi_std;
    if (e.id == Param::kSinkageExponent) return r.plate_spread->n_std;
  }
  return *e.std;
}

json spread_json(const SoilTestReport& r) {
  if (!r.plate_spread) return {{"note", r.plate_spread_note}};
  const PlateTrialSpread& s = *r.plate_spread;
  return {{"trials", s.trials},
          {"widths", s.widths},
          {"combinations", s.combinations},
          {"failed", s.failed},
          {"soil.k_c", {{"mean", s.k_c_mean}, {"std", s.k_c_std}}},
          {"soil.k_phi", {{"mean", s.k_phi_mean}, {"std", s.k_phi_std}}},
          {"soil.sinkage_exponent", {{"mean", s.n_mean}, {"std", s.n_std}}},
          {"correlation_k_c_k_phi", s.correlation_kc_kphi},
          {"meaning", "every combination of one trial per plate width fitted alone; these std are the [priors] std"}};
}

}  // namespace

std::vector<ParamEstimate> determined_params(const SoilTestReport& r) {
  std::vector<ParamEstimate> out;
  if (r.plate) {
    for (const ParamEstimate* e : {&r.plate->k_c, &r.plate->k_phi, &r.plate->n}) out.push_back(*e);
  }
  if (r.shear) out.insert(out.end(), r.shear->params.begin(), r.shear->params.end());
  return out;
}

json soil_tests_json(const SoilTestReport& r) {
  json params = json::object();
  if (r.plate) {
    for (const ParamEstimate* e : {&r.plate->k_c, &r.plate->k_phi, &r.plate->n}) {
      params[param_info(e->id).path] = estimate_json(*e, "plate");
    }
  }
  if (r.shear) {
    for (const ParamEstimate& e : r.shear->params) params[param_info(e.id).path] = estimate_json(e, "shear");
  }
  json out;
  out["params"] = params;
  out["plate"] = r.plate ? plate_json(*r.plate) : json(nullptr);
  if (r.plate) out["plate"]["between_trials"] = spread_json(r);
  out["shear"] = r.shear ? shear_json(*r.shear) : json(nullptr);
  out["samples"] = {{"plate", samples_json(r.plate_data)}, {"shear", samples_json(r.shear_data)}};
  out["errors"] = r.errors;
  out["implausible"] = outside_plausible_range(r);
  return out;
}

std::vector<std::string> outside_plausible_range(const SoilTestReport& r) {
  std::vector<std::string> out;
  for (const ParamEstimate& e : determined_params(r)) {
    if (!e.value) continue;
    const ParamInfo& info = param_info(e.id);
    if (info.plausible.contains(*e.value * info.config_to_si)) continue;
    out.push_back(fmt::format("{} = {:.6g} lies outside the plausible range [{:g}, {:g}] {} of published soils",
                              info.path, *e.value, info.plausible.lower / info.config_to_si,
                              info.plausible.upper / info.config_to_si, info.unit));
  }
  return out;
}

std::vector<std::string> implausible_results(const SoilTestReport& r) {
  std::vector<std::string> out;
  const auto solver = [&out](const char* test, const FitQuality& q) {
    if (!q.converged) out.push_back(std::string(test) + ": the solve did not converge: " + q.solver_message);
  };
  if (r.plate) solver("plate", r.plate->quality);
  if (r.shear) solver("shear", r.shear->quality);
  for (const ParamEstimate& e : determined_params(r)) {
    if (!e.value) continue;
    const ParamInfo& info = param_info(e.id);
    const double lo = info.bounds.lower / info.config_to_si, hi = info.bounds.upper / info.config_to_si;
    if (!(*e.value >= lo && *e.value <= hi)) {
      out.push_back(fmt::format("{} = {:.6g} is outside its physical bounds [{:g}, {:g}] {}", info.path, *e.value, lo,
                                hi, info.unit));
    }
  }
  return out;
}

std::string soil_toml_snippet(const SoilTestReport& r) {
  std::ostringstream o;
  o << "# wtim soil-tests: the soil from plate-sinkage and shear tests (std in the comments).\n"
    << "# Merge into a config's [soil]; [priors] makes them priors of `wtim fit` and `diagnose`.\n";
  if (r.shear && r.shear->law == ShearLaw::kWong)
    o << "# the shear curves follow Wong's law: set [model] shear = \"wong\"\n";
  if (r.plate && !r.plate->separable) {
    o << fmt::format(
        "# k_c and k_phi: not separable from one plate width; k_c / b + k_phi = {:.6g} +- {:.3g} at b = {:g} m\n",
        r.plate->k_equivalent, r.plate->k_equivalent_std, r.plate->widths_m.front());
  }
  o << "[soil]\n";
  std::ostringstream priors;
  for (const ParamEstimate& e : determined_params(r)) {
    if (!e.value) continue;
    o << fmt::format("{} = {:.6g}", soil_key(e.id), *e.value);
    o << (e.std ? fmt::format("  # std {:.3g}\n", *e.std) : std::string("  # std unknown\n"));
    if (wants_prior(r, e))
      priors << fmt::format("{} = {{ mean = {:.6g}, std = {:.3g} }}\n", param_info(e.id).path, *e.value, prior_std(r, e));
  }
  if (!priors.str().empty()) {
    o << "\n" << (r.plate_spread ? "# plate priors' std: the spread between trials (JSON plate.between_trials)\n" : "")
      << "[priors]\n" << priors.str();
  }
  return o.str();
}

std::string soil_config_from_base(const SoilTestReport& r, const std::string& base_path) {
  toml::table config;
  try {
    config = toml::parse_file(base_path);
  } catch (const toml::parse_error& e) {
    throw ConfigError(base_path + ": " + std::string(e.description()));
  }
  toml::table& soil = *config.emplace("soil", toml::table{}).first->second.as_table();
  toml::table& priors = *config.emplace("priors", toml::table{}).first->second.as_table();
  toml::table& prior_soil = *priors.emplace("soil", toml::table{}).first->second.as_table();
  for (const ParamEstimate& e : determined_params(r)) {
    if (!e.value) continue;
    soil.insert_or_assign(soil_key(e.id), *e.value);
    if (wants_prior(r, e))
      prior_soil.insert_or_assign(soil_key(e.id), toml::table{{"mean", *e.value}, {"std", prior_std(r, e)}});
  }
  if (prior_soil.empty()) priors.erase("soil");
  if (priors.empty()) config.erase("priors");
  if (r.shear && r.shear->law == ShearLaw::kWong) {
    config.emplace("model", toml::table{}).first->second.as_table()->insert_or_assign("shear", "wong");
  }
  std::ostringstream o;
  o << "# " << base_path << " with the soil of wtim soil-tests\n" << config << "\n";
  return o.str();
}

}  // namespace wtim::lab
