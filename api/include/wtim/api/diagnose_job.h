// `wtim diagnose` as a function: the lab's diagnosis (lab/diagnose.h) of a
// config and a measurement table, its JSON, and the report folder
// (report.json, residuals.csv, report.html).  The CLI and the Python
// package (wtim.diagnose, Diagnosis.report) call it.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wtim/api/config_priors.h"
#include "wtim/api/request_error.h"
#include "wtim/config/config_reader.h"
#include "wtim/lab/diagnose.h"

namespace wtim::api {

struct DiagnoseRequest {
  MeasurementSource data;
  std::string free = estimator::kDefaultFreeList;  ///< the baseline's free parameters
  int folds = 5;
  unsigned seed = 1;
  std::vector<std::string> candidates;  ///< effect names; empty: every one not enabled
  /// A reference fit (`wtim fit`'s JSON) whose soil and covariance are the
  /// prior of the parameters it shares (reference_prior.h); empty: none.
  std::string reference;
  std::function<void(const std::string&)> progress;
  std::string argument_prefix;  ///< prefixed to "candidates" in messages: "--" on the command line
};

struct DiagnoseJob {
  lab::DiagnoseResult result;
  /// The JSON of `wtim diagnose` (no provenance), or {error, ...} when even
  /// the baseline could not be fitted (`failed`).
  nlohmann::json report;
  bool failed = false;
  std::vector<RejectedRow> rejections;  ///< every rejected row, with its line and reason
};

/// Throws ConfigError for a bad config and RequestError naming an unknown
/// candidate (with the valid names).
DiagnoseJob run_diagnose_job(const ConfigReader& reader, const DiagnoseRequest& request);

/// The valid candidate names, comma-separated (the catalogue's effects).
std::string candidate_names();

/// Writes report.json, residuals.csv and, when `python` has matplotlib,
/// report.html into `dir` (created).  False with the reason in *error when
/// the folder or a file cannot be written; the HTML's absence is a note.
bool write_diagnose_report(const std::string& dir, const DiagnoseJob& job, const std::string& python,
                           std::string* error, std::string* note);

}  // namespace wtim::api
