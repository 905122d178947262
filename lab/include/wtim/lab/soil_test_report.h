// The report of `wtim soil-tests`: JSON shaped like `wtim fit`'s
// (params["soil.k_c"].value / .std / .identifiable, in config units), and the
// [soil] table with sigma that feeds `wtim fit`, `compare` and `diagnose`:
// either a snippet, or a whole config (a base config with its [soil] values
// replaced, [model] shear set to the fitted law, and [priors] added).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wtim/lab/plate_sinkage_fit.h"
#include "wtim/lab/plate_trial_spread.h"
#include "wtim/lab/shear_test_fit.h"

namespace wtim::lab {

struct SoilTestReport {
  std::optional<PlateTable> plate_data;
  std::optional<ShearTable> shear_data;
  std::optional<PlateSinkageFit> plate;
  std::optional<ShearTestFit> shear;
  std::vector<std::string> errors;  ///< a test whose data cannot be fitted, and why
  /// Parameters that get a [priors] entry (those among them that were determined).
  std::vector<Param> prior_params;
  /// The spread between trials (plate_trial_spread.h): the [priors] sigma of
  /// k_c, k_phi and n when there is one; else `plate_spread_note` says why.
  std::optional<PlateTrialSpread> plate_spread;
  std::string plate_spread_note;
};

/// Every determined parameter (value, std), plate ones first.
std::vector<ParamEstimate> determined_params(const SoilTestReport& r);

nlohmann::json soil_tests_json(const SoilTestReport& r);

/// Why the report is not a result, if it is not: a solve that did not
/// converge, or a fitted value outside the parameter table's physical bounds
/// (k_phi = -1e12 from one absurd reading).  Empty: a result.
std::vector<std::string> implausible_results(const SoilTestReport& r);

/// Determined values inside their physical bounds but outside the parameter
/// table's plausible range (the published soils): a warning in the JSON
/// (`implausible`), not a failure; the lab never recommends such a fit.
std::vector<std::string> outside_plausible_range(const SoilTestReport& r);

/// `[soil]` with the determined values (std in comments) and `[priors]`.
std::string soil_toml_snippet(const SoilTestReport& r);

/// The config at `base_path` with the determined [soil] values, the fitted
/// shear law and [priors]; toml++ writes it, so the base's comments are lost.
/// Throws ConfigError naming the file when it cannot be parsed.
std::string soil_config_from_base(const SoilTestReport& r, const std::string& base_path);

}  // namespace wtim::lab
