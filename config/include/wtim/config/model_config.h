// The [soil], [wheel] and [model] tables of a wtim config, as the evaluator's
// Params and ModelOptions.  SI units; angles in degrees with a _deg suffix.
#pragma once

#include <string>

#include "wtim/config/config_reader.h"
#include "wtim/params.h"

namespace wtim {

struct ModelConfig {
  Params<double> params;
  ModelOptions options;
};

/// Reads [soil], [wheel] and [model] from `reader` (marking the keys as used)
/// and validates the result with the evaluator's own checks.  Throws
/// ConfigError naming the key.
ModelConfig read_model_config(const ConfigReader& reader);

/// Reads a file that holds only a model: any other key is an error.
ModelConfig load_model_config(const std::string& path);

/// Reads the [<prefix>effects.<name>] tables: each switches a registered
/// effect on in `opt` and sets its parameters (a key left out keeps the
/// effect's default).  `prefix` is "" for a model, "plant." for the plant's
/// truth-only effects.  Throws ConfigError naming an unknown effect.
void read_effect_tables(const ConfigReader& r, const std::string& prefix, Params<double>* p, ModelOptions* opt);
/// The value of a parameter as written in a config (degrees for angles).
double config_value(const Params<double>& p, Param id);

}  // namespace wtim
