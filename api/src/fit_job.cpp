#include "wtim/api/fit_job.h"

#include <memory>

#include "wtim/config/model_config.h"
#include "wtim/estimator/classifier.h"
#include "wtim/estimator/estimator_config.h"
#include "wtim/estimator/fit_report.h"
#include "wtim/estimator/joint_fit.h"
#include "wtim/estimator/joint_fit_report.h"
#include "wtim/io/status_message.h"
#include "wtim/validate.h"

namespace wtim::api {

namespace {
using namespace wtim::estimator;

/// The start values, in config units, onto the model; it must stay valid.
void apply_start(const FitRequest& request, ModelConfig* model) {
  const std::string arg = request.argument_prefix + "start";
  for (const auto& [name, value] : request.start) {
    Param id;
    if (!resolve_param_name(name, &id)) {
      throw RequestError(arg + ": unknown parameter '" + name + "' (c, phi, K or a dotted config path)");
    }
    model->params[id] = value * param_info(id).config_to_si;
  }
  const Status st = validate_params(model->params, model->options);
  if (!st.ok()) throw RequestError(arg + ": the start values give an invalid model: " + status_message(st));
}

FreeParameters parse_free(const FitRequest& request) {
  try {
    return FreeParameters::parse(request.free, request.argument_prefix + "free");
  } catch (const std::invalid_argument& e) {
    throw RequestError(e.what());
  }
}

/// The samples the model could not evaluate, as rejections naming their line.
void add_model_rejections(const std::vector<RejectedSample>& rejected, const FitReportInputs& report,
                          const std::string& source, FitJob* job) {
  for (const RejectedSample& s : rejected) {
    const int line = report.sample_lines[static_cast<std::size_t>(s.index)];
    job->rejections.push_back(
        {line, source + ":" + std::to_string(line) + ": the model cannot evaluate it: " + s.reason});
  }
}

/// The fit of the samples, classified when a soil library is at hand.
void fit_and_report(FitInput input, const BatchFitSettings& settings, const SoilLibrary* library,
                    FitReportInputs* report, const std::string& source, FitJob* job) {
  ModelConfig fitted = input.model;
  const FitResult result = fit_batch(std::move(input), settings);
  Classification cls;
  if (library != nullptr) {
    Eigen::VectorXd x(result.free.size());
    for (int i = 0; i < result.free.size(); ++i) x[i] = result.params[result.free.id(i)];
    cls = classify(*library, result.free, x, result.posterior.covariance_si, &result.prior);
    report->classification = &cls;
  }
  job->report = fit_report_json(result, *report);
  report->classification = nullptr;
  add_model_rejections(result.rejected_samples, *report, source, job);
  job->failed = result.failed;
  fitted.params = result.params;
  job->fitted = std::move(fitted);
}
/// A slip error correlated in time needs each row's time: a row without
/// time_s is rejected with its line (slip_correlation.h).
void reject_rows_without_time(const std::string& source, MeasurementTable* table) {
  std::vector<Measurement> kept;
  kept.reserve(table->rows.size());
  for (Measurement& m : table->rows) {
    if (m.time_s) {
      kept.push_back(std::move(m));
      continue;
    }
    table->rejected.push_back({m.line, source + ":" + std::to_string(m.line) +
                                           ": time_s is empty, and [noise] slip_correlation_time_s needs each row's time"});
  }
  table->rows = std::move(kept);
}

/// A fit's input as read from its config and table, before any solve.
struct ReadFit {
  FitInput input;
  BatchFitSettings settings;
  FitReportInputs report;
  std::shared_ptr<const SoilLibrary> library;
  std::vector<RejectedRow> rejected;
};

ReadFit read_fit(const ConfigReader& reader, const FitRequest& request) {
  ReadFit f;
  f.input.model = read_model_config(reader);
  f.input.noise = read_noise_config(reader);
  f.settings = read_fit_settings(reader);
  f.settings.progress = request.progress;
  f.report.config_path = reader.source();
  f.report.data_path = request.data.name;
  f.library = load_prior_library(reader, &f.report.notes);
  f.input.free = parse_free(request);
  apply_start(request, &f.input.model);
  f.input.prior = read_prior(reader, f.input.free, f.input.model.params, f.library.get());
  read_online_settings(reader);  // [online] belongs to the same file; check it too
  const MeasurementLimits limits = read_measurement_limits(reader);
  reader.reject_unknown();

  MeasurementTable table = read_measurements_within_limits(request.data, f.input.model, limits);
  if (f.input.noise.input.slip_correlation_time_s > 0.0) reject_rows_without_time(request.data.name, &table);
  f.report.rows_read = static_cast<int>(table.rows.size());
  f.report.sample_lines.reserve(table.rows.size());
  f.input.samples = fit_samples(&table, f.input.noise, f.input.model, &f.report.sample_lines);
  f.report.rejected = table.rejected;
  f.report.notes.insert(f.report.notes.end(), table.notes.begin(), table.notes.end());
  f.rejected = std::move(table.rejected);
  return f;
}

nlohmann::json input_error(const std::string& what, const std::vector<ReadFit>& fits) {
  nlohmann::json samples = nlohmann::json::array();
  for (const ReadFit& f : fits) samples.push_back({{"rows_read", f.report.rows_read}, {"rejected_rows", f.rejected.size()}});
  return {{"error", what}, {"samples", fits.size() == 1 ? samples[0] : samples}};
}
}  // namespace

FitJob run_fit_job(const ConfigReader& reader, const FitRequest& request) {
  std::vector<ReadFit> read;
  read.push_back(read_fit(reader, request));
  ReadFit& f = read.front();
  FitJob job;
  job.rejections = f.rejected;
  try {
    fit_and_report(std::move(f.input), f.settings, f.library.get(), &f.report, request.data.name, &job);
  } catch (const FitError& e) {
    job.report = input_error(e.what(), read);
    job.failed = true;
  }
  return job;
}

FitJob run_joint_fit_job(const std::vector<ConfigReader>& readers, const JointFitRequest& request) {
  const std::string arg = request.argument_prefix;
  if (readers.size() != request.data.size()) {
    throw RequestError(std::to_string(readers.size()) + " " + arg + "config and " + std::to_string(request.data.size()) +
                       " " + arg + "data: a joint fit pairs each data file with its config");
  }
  if (readers.size() < 2) throw RequestError(arg + "shared: a joint fit needs at least two " + arg + "data/" + arg + "config pairs");
  std::vector<ReadFit> read;
  JointFitInput input;
  for (std::size_t d = 0; d < readers.size(); ++d) {
    FitRequest one{request.data[d], request.free, request.start, request.progress, request.argument_prefix};
    read.push_back(read_fit(readers[d], one));
  }
  try {
    input.shared = select_free(read.front().input.free, request.shared, arg + "shared");
  } catch (const std::invalid_argument& e) {
    throw RequestError(e.what());
  }
  FitJob job;
  for (ReadFit& f : read) {
    job.rejections.insert(job.rejections.end(), f.rejected.begin(), f.rejected.end());
    input.datasets.push_back(std::move(f.input));  // the report and settings stay in `read`
  }
  std::vector<FitReportInputs> reports;
  for (const ReadFit& f : read) reports.push_back(f.report);
  try {
    const JointFitResult result = fit_joint(std::move(input), read.front().settings);
    job.report = joint_fit_report_json(result, reports);
    for (std::size_t d = 0; d < read.size(); ++d) {
      add_model_rejections(result.datasets[d].rejected_samples, reports[d], request.data[d].name, &job);
    }
    job.failed = result.failed;
  } catch (const FitError& e) {
    job.report = input_error(e.what(), read);
    job.failed = true;
  }
  return job;
}

}  // namespace wtim::api
