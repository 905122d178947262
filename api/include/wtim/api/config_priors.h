// The [priors] table of a config for the commands that fit (`wtim fit`,
// `wtim diagnose`) and for `wtim compare`, which fits nothing but accepts the
// same file: every prior is read (and checked) once, so that reject_unknown()
// passes, and a fit then asks for the priors of its own free parameters.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wtim/config/config_reader.h"
#include "wtim/config/model_config.h"
#include "wtim/estimator/noise_model.h"
#include "wtim/estimator/prior.h"
#include "wtim/estimator/soil_library.h"
#include "wtim/io/measurement_csv.h"
#include "wtim/io/measurement_limits.h"

namespace wtim::api {

/// The soils.toml of [priors] library (default data/soils.toml), or null with
/// a note when it is absent and no [priors] class needs it.
std::shared_ptr<const estimator::SoilLibrary> load_prior_library(const ConfigReader& reader,
                                                                 std::vector<std::string>* notes);

/// Priors of any free-parameter set at any start, as `wtim fit` reads them
/// (estimator::read_prior), with `library` (load_prior_library; may be
/// null) for a [priors] class.  Checks the priors of every parameter now, so
/// that a bad [priors] key fails before any fitting.
using PriorFunction = std::function<estimator::Prior(const estimator::FreeParameters&, const Params<double>&)>;
PriorFunction read_config_priors(const ConfigReader& reader, const Params<double>& params,
                                 std::shared_ptr<const estimator::SoilLibrary> library);

/// The model of a config that may also hold the estimator's tables ([noise],
/// [priors], [fit], [online]): they are checked, not used, so that one file
/// serves every command (`eval`, `sweep`, `bench`, `compare`).  Throws
/// ConfigError naming an unknown or bad key.
ModelConfig load_model_config_with_estimator_tables(const std::string& path, estimator::NoiseConfig* noise = nullptr,
                                                   MeasurementLimits* limits = nullptr);
/// The same for a config already parsed (a string, a Python dict).
ModelConfig model_config_with_estimator_tables(const ConfigReader& reader, estimator::NoiseConfig* noise = nullptr,
                                              MeasurementLimits* limits = nullptr);

/// Where a measurement table comes from: a CSV file, or the CSV's text
/// (a pandas DataFrame written with to_csv), named for messages.
struct MeasurementSource {
  std::string name;                 ///< the path, or e.g. "DataFrame"
  std::optional<std::string> text;  ///< the CSV itself; absent: read the file `name`
};

/// The measurement CSV, its slip derived with the config's wheel radius, and
/// rows outside `limits` ([limits]) rejected with their line and value.
MeasurementTable read_measurements_within_limits(const MeasurementSource& source, const ModelConfig& model,
                                                 const MeasurementLimits& limits);

/// The fit samples of the table's rows with their input noise resolved
/// (the row's columns, else `noise`'s).  A row whose input noise cannot be
/// resolved moves to table->rejected with its line and reason; `lines`,
/// when given, gets the line of each sample.
std::vector<estimator::FitSample> fit_samples(MeasurementTable* table, const estimator::NoiseConfig& noise,
                                              const ModelConfig& model, std::vector<int>* lines = nullptr);

}  // namespace wtim::api
