#include "wtim/api/diagnose_job.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <fstream>
#include <stdexcept>

#include "wtim/api/reference_prior.h"

#include "wtim/config/hardware_facts.h"
#include "wtim/estimator/estimator_config.h"
#include "wtim/lab/catalogue.h"
#include "wtim/lab/html_report.h"
#include "wtim/lab/report_json.h"

namespace wtim::api {

namespace {
/// One row per sample: inputs, measured, baseline and after predictions;
/// then each prediction's sigma from its fit's covariance (empty: unknown).
bool write_residuals_csv(const std::string& path, const lab::DiagnoseResult& r) {
  std::ofstream o(path);
  o << "slip,slip_angle_deg,load_N,status_baseline,status_after";
  for (const char* c : kChannelColumns) o << ",measured_" << c << ",sigma_" << c << ",baseline_" << c << ",after_" << c;
  for (const char* c : kChannelColumns) o << ",sigma_baseline_" << c << ",sigma_after_" << c;
  o << "\n";
  const auto sigma_cell = [&o](const std::vector<lab::ChannelArray>& v, std::size_t i, std::size_t k) {
    o << ",";
    if (i < v.size() && v[i][k] >= 0.0) o << v[i][k];
  };
  for (std::size_t i = 0; i < r.samples_used.size(); ++i) {
    const estimator::FitSample& s = r.samples_used[i];
    o << s.slip << "," << s.slip_angle_rad / kDegToRad << "," << s.load_N << "," << r.baseline_eval[i].status << ","
      << r.after_eval[i].status;
    for (int c = 0; c < kNumChannels; ++c) {
      const auto k = static_cast<std::size_t>(c);
      if (!s.has(c)) {
        o << ",,,,";
        continue;
      }
      o << "," << s.value[k] << "," << s.sigma[k] << ",";
      if (r.baseline_eval[i].ok()) o << r.baseline_eval[i].predicted[k];
      o << ",";
      if (r.after_eval[i].ok()) o << r.after_eval[i].predicted[k];
    }
    for (std::size_t k = 0; k < kNumChannels; ++k) {
      const bool has = s.has(static_cast<int>(k));
      if (!has) {
        o << ",,";
        continue;
      }
      sigma_cell(r.baseline_prediction_sigma, i, k);
      sigma_cell(r.after_prediction_sigma, i, k);
    }
    o << "\n";
  }
  return static_cast<bool>(o << std::flush);
}

/// The rows' `group` labels as numbers, when every row has one; else empty
/// (the lab groups by design point).  `table.rows` are the samples' rows.
std::vector<int> group_labels(const MeasurementTable& table) {
  std::map<std::string, int> ids;
  std::vector<int> out;
  for (const Measurement& m : table.rows) {
    if (!m.group) return {};
    out.push_back(ids.emplace(*m.group, static_cast<int>(ids.size())).first->second);
  }
  return out;
}

std::vector<std::string> checked_candidates(const DiagnoseRequest& request) {
  for (const std::string& name : request.candidates) {
    if (!lab::find_effect(name)) {
      throw RequestError(request.argument_prefix + "candidates: unknown effect '" + name + "'; the candidates are " +
                         candidate_names());
    }
  }
  return request.candidates;
}
}  // namespace

std::string candidate_names() {
  std::string out;
  for (const lab::LabEffect& e : lab::effect_catalogue()) out += (out.empty() ? "" : ", ") + e.name;
  return out;
}

DiagnoseJob run_diagnose_job(const ConfigReader& reader, const DiagnoseRequest& request) {
  const ModelConfig model = read_model_config(reader);
  const estimator::NoiseConfig noise = estimator::read_noise_config(reader);
  lab::DiagnoseSettings settings;
  std::vector<std::string> notes;
  const std::shared_ptr<const estimator::SoilLibrary> library = load_prior_library(reader, &notes);
  settings.prior = read_config_priors(reader, model.params, library);  // as wtim fit reads [priors]
  if (!request.reference.empty()) {
    const ReferenceFit reference = read_reference_fit(request.reference);
    settings.prior = with_reference(reference, settings.prior);
    notes.push_back("prior: the soil of the reference fit " + request.reference + " (" +
                    std::to_string(reference.params.size()) + " parameters, with its covariance)");
  }
  settings.library = library.get();  // the classes a plausible soil lies in
  settings.prior_class = estimator::read_prior_class(reader).value_or("");
  settings.fit = estimator::read_fit_settings(reader);
  estimator::read_online_settings(reader);
  const MeasurementLimits limits = estimator::read_measurement_limits(reader);
  const std::vector<const HardwareFact*> hardware = read_hardware_facts(reader);
  reader.reject_unknown();
  settings.free_list = request.free;
  settings.folds = request.folds;
  settings.seed = request.seed;
  settings.candidates = checked_candidates(request);
  settings.progress = request.progress;
  nlohmann::json excluded = nlohmann::json::array();
  for (const HardwareFact* f : hardware) {
    if (std::find(settings.candidates.begin(), settings.candidates.end(), f->contradicts) != settings.candidates.end()) {
      throw RequestError(std::string("--candidates names ") + f->contradicts + ", which the config rules out: hardware." +
                         f->key + " = true (" + f->meaning + ")");
    }
    settings.excluded.push_back(f->contradicts);
    excluded.push_back({{"effect", f->contradicts}, {"fact", std::string("hardware.") + f->key}});
    notes.push_back(std::string(f->contradicts) + " not tried: the config states hardware." + f->key + " = true (" +
                    f->meaning + ")");
  }

  MeasurementTable table = read_measurements_within_limits(request.data, model, limits);
  const std::vector<estimator::FitSample> samples = fit_samples(&table, noise, model);
  settings.groups = group_labels(table);
  DiagnoseJob job;
  job.rejections = table.rejected;
  try {
    job.result = lab::diagnose(model, noise, samples, settings);
    job.report = lab::diagnose_json(job.result);
    job.report["rejected_rows"] = table.rejected.size();
    job.report["notes"] = notes;
    job.report["excluded_by_hardware"] = excluded;
  } catch (const estimator::FitError& e) {
    job.report = {{"error", e.what()}, {"rows_read", table.rows.size()}, {"rejected_rows", table.rejected.size()}};
    job.failed = true;
  }
  return job;
}

bool write_diagnose_report(const std::string& dir, const DiagnoseJob& job, const std::string& python,
                           std::string* error, std::string* note) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    *error = "cannot create '" + dir + "': " + ec.message();
    return false;
  }
  if (!(std::ofstream(dir + "/report.json") << job.report.dump(2) << "\n")) {
    *error = "writing '" + dir + "/report.json' failed";
    return false;
  }
  if (job.failed) return true;  // no rows to show: report.json says why
  if (!write_residuals_csv(dir + "/residuals.csv", job.result)) {
    *error = "writing '" + dir + "/residuals.csv' failed";
    return false;
  }
  std::string html_error;
  if (!lab::write_html_report(dir, python, &html_error)) *note = "no HTML report: " + html_error;
  return true;
}

}  // namespace wtim::api
