#include "wtim/estimator/estimator_config.h"

#include <cmath>

namespace wtim::estimator {

namespace {
double positive(const ConfigReader& r, const std::string& key, double fallback) {
  const double v = r.number_or(key, fallback);
  if (!(v > 0.0)) throw ConfigError(r.source() + ": key '" + key + "' must be > 0");
  return v;
}

double non_negative(const ConfigReader& r, const std::string& key, double fallback) {
  const double v = r.number_or(key, fallback);
  if (!(v >= 0.0)) throw ConfigError(r.source() + ": key '" + key + "' must be >= 0, not " + std::to_string(v));
  return v;
}

int positive_int(const ConfigReader& r, const std::string& key, int fallback) {
  const double v = r.number_or(key, fallback);
  if (!(v >= 1.0 && v == std::floor(v) && v < 1e9)) {
    throw ConfigError(r.source() + ": key '" + key + "' must be a positive integer");
  }
  return static_cast<int>(v);
}


bool apply_overrides(const ConfigReader& r, const FreeParameters& free, Prior* prior) {
  bool any = false;
  for (int i = 0; i < free.size(); ++i) {
    const ParamInfo& info = param_info(free.id(i));
    const std::string base = std::string("priors.") + info.path;
    const auto k = static_cast<std::size_t>(i);
    if (const auto mean = r.optional_number(base + ".mean")) {
      prior->mean_si[k] = *mean * info.config_to_si;
      any = true;
    }
    if (const auto std = r.optional_number(base + ".std")) {
      if (!(*std > 0.0)) throw ConfigError(r.source() + ": key '" + base + ".std' must be > 0");
      prior->std_si[k] = *std * info.config_to_si;
      any = true;
    }
  }
  // A prior on a parameter this fit holds fixed is not a misspelt key: a
  // config written by `wtim soil-tests` carries k_c, k_phi and n priors for
  // the fits that free them, and must still serve a fit of c, phi and K.
  // They are read (so the reader knows them) and checked, and have no effect.
  for (const ParamInfo& info : kParamInfo) {
    if (free.index_of(info.id) >= 0) continue;
    const std::string base = std::string("priors.") + info.path;
    (void)r.optional_number(base + ".mean");
    if (const auto std = r.optional_number(base + ".std"); std && !(*std > 0.0)) {
      throw ConfigError(r.source() + ": key '" + base + ".std' must be > 0");
    }
  }
  return any;
}
}  // namespace

std::string read_library_path(const ConfigReader& reader) {
  return reader.optional_string("priors.library").value_or(default_soil_library_path());
}

std::optional<std::string> read_prior_class(const ConfigReader& reader) {
  return reader.optional_string("priors.class");
}

Prior class_prior(const SoilClass& c, const FreeParameters& free, Prior prior) {
  for (int i = 0; i < free.size(); ++i) {
    if (const SoilValue* v = c.find(free.id(i))) {
      prior.mean_si[static_cast<std::size_t>(i)] = v->value_si;
      prior.std_si[static_cast<std::size_t>(i)] = v->std_si;
    }
  }
  prior.source = "soils.toml class '" + c.id + "'";
  return prior;
}

Prior read_prior(const ConfigReader& reader, const FreeParameters& free, const Params<double>& params,
                 const SoilLibrary* library) {
  Prior prior = weak_prior(free, params);
  if (const auto id = read_prior_class(reader)) {
    const SoilClass* c = library != nullptr ? library->find(*id) : nullptr;
    if (c == nullptr) throw ConfigError(reader.source() + ": key 'priors.class' = '" + *id + "' is not in soils.toml");
    prior = class_prior(*c, free, prior);
  }
  if (apply_overrides(reader, free, &prior)) prior.source += " + config [priors]";
  return prior;
}

BatchFitSettings read_fit_settings(const ConfigReader& r) {
  BatchFitSettings s;
  s.budget.max_iterations = positive_int(r, "fit.max_iterations", s.budget.max_iterations);
  s.budget.max_solver_time_s = positive(r, "fit.max_solver_time_s", s.budget.max_solver_time_s);
  s.residual.huber_threshold = r.number_or("fit.huber_threshold", s.residual.huber_threshold);
  if (s.residual.huber_threshold < 0.0) throw ConfigError(r.source() + ": key 'fit.huber_threshold' must be >= 0");
  s.residual.equilibrium_rel_sigma = positive(r, "fit.equilibrium_rel_sigma", s.residual.equilibrium_rel_sigma);
  s.accuracy = read_accuracy_targets(r);
  s.accuracy.prior_ratio = positive(r, "fit.identifiable_ratio", s.accuracy.prior_ratio);
  s.multi_start = r.boolean_or("fit.multi_start", s.multi_start);
  s.sandwich = r.boolean_or("fit.sandwich", s.sandwich);
  s.max_rows = positive_int(r, "fit.max_rows", s.max_rows);
  const std::string method =
      r.choice_or("fit.input_noise", {"effective_variance", "errors_in_variables"}, "effective_variance");
  s.input_noise = method == "errors_in_variables" ? InputNoiseMethod::kErrorsInVariables
                                                  : InputNoiseMethod::kEffectiveVariance;
  return s;
}

AccuracyTargets read_accuracy_targets(const ConfigReader& r) {
  AccuracyTargets t = AccuracyTargets::from_parameter_table();
  for (int i = 0; i < kNumParams; ++i) {
    const ParamInfo& info = param_info(static_cast<Param>(i));
    const std::string key = std::string("accuracy.") + info.path;
    const auto v = r.optional_numbers<2>(key);
    if (!v) continue;
    const double absolute = (*v)[0], relative = (*v)[1];
    if (!(absolute >= 0.0 && relative >= 0.0 && absolute + relative > 0.0 && std::isfinite(absolute) &&
          std::isfinite(relative))) {
      throw ConfigError(r.source() + ": key '" + key + "' = [" + std::to_string(absolute) + ", " +
                        std::to_string(relative) + "] must be [2-sigma in " + info.unit +
                        " >= 0, relative >= 0], not both 0");
    }
    t.two_sigma[static_cast<std::size_t>(i)] = AccuracyTarget{absolute * info.config_to_si, relative};
  }
  return t;
}

OnlineSettings read_online_settings(const ConfigReader& r) {
  OnlineSettings s;
  s.accuracy = read_accuracy_targets(r);
  s.window_capacity = positive_int(r, "online.window", s.window_capacity);
  s.min_samples = positive_int(r, "online.min_samples", s.min_samples);
  s.min_samples_after_change = positive_int(r, "online.min_samples_after_change", s.min_samples_after_change);
  s.converged_max_chi2_per_dof = positive(r, "online.converged_max_chi2_per_dof", s.converged_max_chi2_per_dof);
  s.solve_every_samples = positive_int(r, "online.solve_every_samples", s.solve_every_samples);
  s.solve_period_s = non_negative(r, "online.solve_period_s", s.solve_period_s);
  s.budget.max_iterations = positive_int(r, "online.max_iterations", s.budget.max_iterations);
  s.budget.max_solver_time_s = positive(r, "online.max_solver_time_s", s.budget.max_solver_time_s);
  s.acquisition_budget.max_iterations =
      positive_int(r, "online.acquisition_max_iterations", s.acquisition_budget.max_iterations);
  s.acquisition_budget.max_solver_time_s =
      positive(r, "online.acquisition_max_solver_time_s", s.acquisition_budget.max_solver_time_s);
  s.budget.function_tolerance = positive(r, "online.function_tolerance", s.budget.function_tolerance);
  s.gate.outlier_sigma = positive(r, "online.outlier_sigma", s.gate.outlier_sigma);
  s.gate.max_load_N = positive(r, "online.max_load_N", s.gate.max_load_N);
  s.change.false_alarms_per_hour =
      positive(r, "online.change_false_alarms_per_hour", s.change.false_alarms_per_hour);
  s.change.exceed_probability = positive(r, "online.change_exceed_probability", s.change.exceed_probability);
  if (s.change.exceed_probability >= 0.5) {
    throw ConfigError(r.source() + ": key 'online.change_exceed_probability' must be in (0, 0.5), got " +
                      std::to_string(s.change.exceed_probability));
  }
  s.residual.huber_threshold = r.number_or("online.huber_threshold", s.residual.huber_threshold);
  // Off where an update must stay short (e.g. under emulation): the
  // multi-start's short solves have no time budget of their own.
  s.multi_start = r.boolean_or("online.multi_start", s.multi_start);
  s.sandwich = r.boolean_or("online.sandwich", s.sandwich);
  return s;
}

MeasurementLimits read_measurement_limits(const ConfigReader& r) {
  MeasurementLimits l;
  for (int c = 0; c < kNumChannels; ++c) {
    if (c == static_cast<int>(Channel::kSinkage)) continue;  // in radii, below
    const auto k = static_cast<std::size_t>(c);
    l.max_abs[k] = positive(r, std::string("limits.") + kChannelColumns[k], l.max_abs[k]);
  }
  l.max_sinkage_radii = positive(r, "limits.sinkage_radii", l.max_sinkage_radii);
  l.max_load_N = positive(r, "limits.load_N", l.max_load_N);
  return l;
}

}  // namespace wtim::estimator
