// The estimator's tables of a wtim config, read with the same strict
// ConfigReader as the model ([soil] [wheel] [model]):
//
//   [noise]    drawbar_std_N, lateral_std_N, torque_std_Nm, sinkage_std_m
//   [priors]   class = "<soils.toml id>", library = "<path>",
//              and per parameter <dotted path> = { mean = ..., std = ... }
//              in config units (e.g. soil.friction_angle_deg = { std = 5 })
//   [fit]      max_iterations, max_solver_time_s, huber_threshold,
//              equilibrium_rel_sigma, identifiable_ratio, multi_start, max_rows
//   [online]   see OnlineSettings
//   [accuracy] per parameter <dotted path> = [2-sigma in config units, relative]:
//              what "identifiable" and LOW_EXCITATION ask (default: the
//              parameter table's accuracy targets)
//
// The tool calls reject_unknown() after every reader has run.
#pragma once

#include <optional>
#include <string>

#include "wtim/config/config_reader.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/online_estimator.h"
#include "wtim/io/measurement_limits.h"
#include "wtim/estimator/prior.h"
#include "wtim/estimator/soil_library.h"

namespace wtim::estimator {

/// The [accuracy] table over the parameter table's defaults.
AccuracyTargets read_accuracy_targets(const ConfigReader& r);

/// `base` with the entries of `free` that class `c` gives replaced by the
/// class's values and spreads (the others keep their base prior).
Prior class_prior(const SoilClass& c, const FreeParameters& free, Prior base);
/// Priors for `free` around the start values in `params`: weak defaults,
/// then a soils.toml class if [priors] class names one, then per-parameter
/// overrides.  `library` may be null unless [priors] class is set.
Prior read_prior(const ConfigReader& reader, const FreeParameters& free, const Params<double>& params,
                 const SoilLibrary* library);

/// [priors] library, else the default data/soils.toml.
std::string read_library_path(const ConfigReader& reader);
/// [priors] class, if any.
std::optional<std::string> read_prior_class(const ConfigReader& reader);

BatchFitSettings read_fit_settings(const ConfigReader& reader);
OnlineSettings read_online_settings(const ConfigReader& reader);
/// [limits]: drawbar_N, lateral_N, torque_Nm, load_N, sinkage_radii (each > 0).
MeasurementLimits read_measurement_limits(const ConfigReader& reader);

}  // namespace wtim::estimator
