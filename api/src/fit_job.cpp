#include "wtim/api/fit_job.h"

#include <memory>

#include "wtim/config/model_config.h"
#include "wtim/estimator/classifier.h"
#include "wtim/estimator/estimator_config.h"
#include "wtim/estimator/fit_report.h"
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
  for (const RejectedSample& s : result.rejected_samples) {
    const int line = report->sample_lines[static_cast<std::size_t>(s.index)];
    job->rejections.push_back(
        {line, source + ":" + std::to_string(line) + ": the model cannot evaluate it: " + s.reason});
  }
  job->failed = result.failed;
  fitted.params = result.params;
  job->fitted = std::move(fitted);
}
}  // namespace

FitJob run_fit_job(const ConfigReader& reader, const FitRequest& request) {
  FitInput input;
  input.model = read_model_config(reader);
  input.noise = read_noise_config(reader);
  BatchFitSettings settings = read_fit_settings(reader);
  settings.progress = request.progress;
  FitReportInputs report;
  report.config_path = reader.source();
  report.data_path = request.data.name;
  const std::shared_ptr<const SoilLibrary> library = load_prior_library(reader, &report.notes);
  input.free = parse_free(request);
  apply_start(request, &input.model);
  input.prior = read_prior(reader, input.free, input.model.params, library.get());
  read_online_settings(reader);  // [online] belongs to the same file; check it too
  const MeasurementLimits limits = read_measurement_limits(reader);
  reader.reject_unknown();

  MeasurementTable table = read_measurements_within_limits(request.data, input.model, limits);
  report.rows_read = static_cast<int>(table.rows.size());
  report.sample_lines.reserve(table.rows.size());
  input.samples = fit_samples(&table, input.noise, input.model, &report.sample_lines);
  report.rejected = table.rejected;
  report.notes.insert(report.notes.end(), table.notes.begin(), table.notes.end());
  std::vector<Measurement>().swap(table.rows);  // the samples hold what the fit needs

  FitJob job;
  job.rejections = table.rejected;
  try {
    fit_and_report(std::move(input), settings, library.get(), &report, request.data.name, &job);
  } catch (const FitError& e) {
    job.report = {{"error", e.what()},
                  {"samples", {{"rows_read", report.rows_read}, {"rejected_rows", table.rejected.size()}}}};
    job.failed = true;
  }
  return job;
}

}  // namespace wtim::api
