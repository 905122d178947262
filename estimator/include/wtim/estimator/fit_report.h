// The JSON report of `wtim fit`.  Values are in config units (phi in deg):
//   params["soil.friction_angle_deg"].value / .std / .identifiable
//   correlation, information (eigen-analysis), rms per channel, noise source,
//   solver (iterations, convergence, termination), samples (rejected rows),
//   failed / failure: the solve is not a result (FitResult::failed).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/classifier.h"
#include "wtim/io/measurement_csv.h"

namespace wtim::estimator {

struct FitReportInputs {
  std::string config_path;
  std::string data_path;
  int rows_read = 0;                  ///< valid rows of the CSV
  std::vector<RejectedRow> rejected;  ///< rows the CSV reader rejected
  std::vector<int> sample_lines;      ///< the CSV line of each FitInput sample, for the model's rejections
  std::vector<std::string> notes;     ///< e.g. ignored columns
  const Classification* classification = nullptr;
};

nlohmann::json fit_report_json(const FitResult& r, const FitReportInputs& in);

/// A matrix as rows of numbers.
nlohmann::json matrix_json(const Eigen::MatrixXd& m);
/// {channel column: {rms, rms_normalised, count, sigma, noise_source}} of the measured channels.
nlohmann::json channel_rms_json(const std::array<ChannelReport, kNumChannels>& channels);
/// The rows the reader rejected and the samples the model could not
/// evaluate, as [{line, reason}].
nlohmann::json rejected_rows_json(const FitReportInputs& in, const std::vector<RejectedSample>& model_rejected);

/// Value of free parameter i in config units.
double config_units(const FreeParameters& free, int i, double si);

}  // namespace wtim::estimator
