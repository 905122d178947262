// fit, compare and diagnose through wtim::api, the code behind `wtim fit`,
// `wtim compare` and `wtim diagnose`: the reports are their JSON, as text.
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "wtim/api/compare_job.h"
#include "wtim/api/diagnose_job.h"
#include "wtim/api/fit_job.h"
#include "wtim/lab/report_json.h"

namespace py = pybind11;

namespace wtim::python {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

api::MeasurementSource source_of(const std::string& csv_text, const std::string& name) { return {name, csv_text}; }

py::list rejected_list(const std::vector<RejectedRow>& rows) {
  py::list out;
  for (const RejectedRow& r : rows) out.append(py::make_tuple(r.line, r.reason));
  return out;
}

/// Columns of the per-row comparison: line, status, and per channel the
/// measured value, its sigma, the prediction and the residual.
py::dict row_columns(const api::CompareJob& job) {
  const std::size_t n = job.samples.size();
  py::dict out;
  out["line"] = job.lines;
  std::vector<std::string> status(n);
  for (std::size_t i = 0; i < n; ++i) status[i] = job.eval[i].status;
  out["status"] = status;
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    std::vector<double> measured(n, kNaN), sigma(n, kNaN), predicted(n, kNaN), residual(n, kNaN);
    for (std::size_t i = 0; i < n; ++i) {
      const estimator::FitSample& s = job.samples[i];
      if (job.eval[i].ok()) predicted[i] = job.eval[i].predicted[k];
      if (!s.has(c)) continue;
      measured[i] = s.value[k];
      sigma[i] = s.sigma[k];
      if (job.eval[i].ok()) residual[i] = job.eval[i].residual[k];
    }
    const std::string col = kChannelColumns[k];
    out[py::str("measured_" + col)] = measured;
    out[py::str("sigma_" + col)] = sigma;
    out[py::str("predicted_" + col)] = predicted;
    out[py::str("residual_" + col)] = residual;
  }
  return out;
}

/// (report JSON, failed, rejections): the report is a result only when not failed.
py::tuple fit(const std::string& toml_text, const std::string& config_name, const std::string& csv_text,
              const std::string& data_name, const std::string& free,
              const std::vector<std::pair<std::string, double>>& start) {
  api::FitRequest request;
  request.data = source_of(csv_text, data_name);
  request.free = free;
  request.start = start;
  api::FitJob job;
  {
    py::gil_scoped_release release;
    job = api::run_fit_job(ConfigReader::from_string(toml_text, config_name), request);
  }
  return py::make_tuple(job.report.dump(), job.failed, rejected_list(job.rejections));
}

/// The joint fit of several (config, CSV) pairs: (report JSON, failed, rejections).
py::tuple fit_joint(const std::vector<std::string>& toml_texts, const std::vector<std::string>& config_names,
                    const std::vector<std::string>& csv_texts, const std::vector<std::string>& data_names,
                    const std::string& free, const std::string& shared,
                    const std::vector<std::pair<std::string, double>>& start) {
  api::JointFitRequest request;
  for (std::size_t d = 0; d < csv_texts.size() && d < data_names.size(); ++d) {
    request.data.push_back(source_of(csv_texts[d], data_names[d]));
  }
  request.free = free;
  request.shared = shared;
  request.start = start;
  std::vector<ConfigReader> readers;
  for (std::size_t d = 0; d < toml_texts.size() && d < config_names.size(); ++d) {
    readers.push_back(ConfigReader::from_string(toml_texts[d], config_names[d]));
  }
  api::FitJob job;
  {
    py::gil_scoped_release release;
    job = api::run_joint_fit_job(readers, request);
  }
  return py::make_tuple(job.report.dump(), job.failed, rejected_list(job.rejections));
}

/// (analysis JSON or "" without usable rows, per-row columns, rejected rows).
py::tuple compare(const std::string& toml_text, const std::string& config_name, const std::string& csv_text,
                  const std::string& data_name) {
  api::CompareJob job;
  {
    py::gil_scoped_release release;
    job = api::run_compare_job(ConfigReader::from_string(toml_text, config_name), source_of(csv_text, data_name));
  }
  const std::string analysis = job.samples.empty() ? "" : lab::analysis_json(job.analysis).dump();
  return py::make_tuple(analysis, row_columns(job), rejected_list(job.rejected));
}

/// A finished diagnosis: its JSON, and its report folder on request.
class DiagnosisCore {
 public:
  explicit DiagnosisCore(api::DiagnoseJob job) : job_(std::move(job)) {}
  std::string report_json() const { return job_.report.dump(); }
  bool failed() const { return job_.failed; }
  py::list rejections() const { return rejected_list(job_.rejections); }
  /// The note (e.g. no HTML without matplotlib), or "".  Raises OSError when the folder cannot be written.
  std::string write_report(const std::string& dir, const std::string& python) const {
    std::string error, note;
    if (!api::write_diagnose_report(dir, job_, python, &error, &note)) throw py::value_error("report: " + error);
    return note;
  }

 private:
  api::DiagnoseJob job_;
};

DiagnosisCore diagnose(const std::string& toml_text, const std::string& config_name, const std::string& csv_text,
                       const std::string& data_name, const std::string& free, int folds, unsigned seed,
                       const std::vector<std::string>& candidates, const std::string& reference) {
  api::DiagnoseRequest request;
  request.reference = reference;
  request.data = source_of(csv_text, data_name);
  request.free = free;
  request.folds = folds;
  request.seed = seed;
  request.candidates = candidates;
  py::gil_scoped_release release;
  return DiagnosisCore(api::run_diagnose_job(ConfigReader::from_string(toml_text, config_name), request));
}
}  // namespace

void register_jobs(py::module_& m) {
  m.def("fit", &fit, py::arg("toml_text"), py::arg("config_name"), py::arg("csv_text"), py::arg("data_name"),
        py::arg("free"), py::arg("start"));
  m.def("fit_joint", &fit_joint, py::arg("toml_texts"), py::arg("config_names"), py::arg("csv_texts"),
        py::arg("data_names"), py::arg("free"), py::arg("shared"), py::arg("start"));
  m.def("compare", &compare, py::arg("toml_text"), py::arg("config_name"), py::arg("csv_text"),
        py::arg("data_name"));
  py::class_<DiagnosisCore>(m, "DiagnosisCore")
      .def("report_json", &DiagnosisCore::report_json)
      .def_property_readonly("failed", &DiagnosisCore::failed)
      .def_property_readonly("rejections", &DiagnosisCore::rejections)
      .def("write_report", &DiagnosisCore::write_report, py::arg("dir"), py::arg("python"));
  m.def("diagnose", &diagnose, py::arg("toml_text"), py::arg("config_name"), py::arg("csv_text"),
        py::arg("data_name"), py::arg("free"), py::arg("folds"), py::arg("seed"), py::arg("candidates"),
        py::arg("reference") = "");
  m.attr("CANDIDATES") = api::candidate_names();
  std::vector<std::string> channels(kChannelColumns.begin(), kChannelColumns.end());
  m.attr("CHANNEL_COLUMNS") = channels;
  std::vector<std::string> std_columns(kChannelStdColumns.begin(), kChannelStdColumns.end());
  m.attr("CHANNEL_STD_COLUMNS") = std_columns;
}

}  // namespace wtim::python
