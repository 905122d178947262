// `wtim compare` as a function: the model at the config's parameters against
// a measurement table, per row and summarised (lab/residuals.h).  The CLI
// and the Python package (wtim.compare, FitResult.predict) call it.
#pragma once

#include <string>
#include <vector>

#include "wtim/api/config_priors.h"
#include "wtim/config/config_reader.h"
#include "wtim/lab/residuals.h"

namespace wtim::api {

struct CompareJob {
  ModelConfig model;
  std::vector<estimator::FitSample> samples;  ///< the usable rows, sigmas resolved
  std::vector<int> lines;                     ///< the CSV line of each sample
  std::vector<lab::SampleEvaluation> eval;    ///< by sample
  lab::ResidualAnalysis analysis;
  std::vector<RejectedRow> rejected;          ///< rows the reader, the limits or the input noise rejected
};

/// Reads the config (every table checked, unknown keys rejected) and the
/// table, and evaluates.  Throws ConfigError for a bad config and
/// std::runtime_error for a file or header that cannot be read; a table
/// without usable rows gives samples.empty().
CompareJob run_compare_job(const ConfigReader& reader, const MeasurementSource& data);

}  // namespace wtim::api
