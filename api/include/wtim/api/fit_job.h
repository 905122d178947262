// `wtim fit` as a function: a config and a measurement table in, the fit's
// JSON report out.  The CLI and the Python package (wtim.fit) both call it,
// so that they read the same tables, reject the same rows and fail alike.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wtim/api/config_priors.h"
#include "wtim/api/request_error.h"
#include "wtim/config/config_reader.h"
#include "wtim/estimator/batch_fit.h"

namespace wtim::api {

struct FitRequest {
  MeasurementSource data;
  std::string free = estimator::kDefaultFreeList;  ///< c, phi, K or dotted config paths
  /// Start values in config units (phi in deg), by name as `free` names them.
  std::vector<std::pair<std::string, double>> start;
  std::function<void(const std::string&)> progress;  ///< a line of progress (BatchFitSettings)
  /// Prefixed to "free" and "start" in messages: "--" on the command line.
  std::string argument_prefix;
};

struct FitJob {
  /// The report of `wtim fit` (fit_report.h), or {error, samples} when the
  /// input could not be fitted at all.  No provenance: the caller knows
  /// where the inputs came from.
  nlohmann::json report;
  /// True when the report is not a result: the solve failed, stopped at its
  /// start, or the input could not be fitted (`report.error`).
  bool failed = false;
  /// Every rejected row and every sample the model could not evaluate, with
  /// its line and the reason (which names the source and the line).
  std::vector<RejectedRow> rejections;
  /// The fitted model (the config with the free parameters at the solution),
  /// when the fit ran.
  std::optional<ModelConfig> fitted;
};

/// A joint fit (issue 15, item 3): several datasets, each with its config,
/// that share some of the free parameters (joint_fit.h).
struct JointFitRequest {
  std::vector<MeasurementSource> data;  ///< one per config, in order
  std::string free = estimator::kDefaultFreeList;  ///< freed in every dataset
  /// The shared ones among `free`: names, dotted paths or prefixes such as
  /// "soil.*"; the rest are each dataset's own.
  std::string shared;
  std::vector<std::pair<std::string, double>> start;  ///< in every dataset
  std::function<void(const std::string&)> progress;
  std::string argument_prefix;
};

/// Reads [noise], [priors], [fit], [online], [accuracy] and [limits] from
/// `reader` (rejecting unknown keys), then fits.  Throws ConfigError for a
/// bad config and RequestError for a bad request; bad rows are rejections.
FitJob run_fit_job(const ConfigReader& reader, const FitRequest& request);

/// Reads each config as run_fit_job does and fits jointly; the [fit]
/// settings are the first config's.  `readers` and `request.data` pair up.
/// The report is joint_fit_report_json's; `fitted` is left empty.
FitJob run_joint_fit_job(const std::vector<ConfigReader>& readers, const JointFitRequest& request);

}  // namespace wtim::api
