// wtim fit: batch soil-parameter fit of a measurement CSV (issue 3), as JSON.
//   wtim fit --config FILE --data CSV [--free c,phi,K] [--start c=1000,phi=30,K=0.01]
#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "wtim/io/provenance.h"
#include "cli_values.h"
#include "commands.h"
#include "config_priors.h"
#include "wtim/config/model_config.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/classifier.h"
#include "wtim/estimator/estimator_config.h"
#include "wtim/estimator/fit_report.h"
#include "wtim/io/measurement_csv.h"
#include "wtim/io/status_message.h"
#include "wtim/validate.h"

namespace wtim::cli {

namespace {
using namespace wtim::estimator;

struct FitFlags {
  std::string config, data, free = kDefaultFreeList, start, output;
  bool quiet = false;
};

/// "--start c=1000,phi=30": start values in config units.
void apply_start(const std::string& text, Params<double>* p) {
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    Param id;
    if (eq == std::string::npos || !resolve_param_name(item.substr(0, eq), &id)) {
      throw CLI::ValidationError("--start",
                                 "expects NAME=VALUE,... with c, phi, K or dotted paths, got '" + item + "'");
    }
    const std::vector<double> v = parse_list("--start", item.substr(eq + 1));
    if (v.size() != 1) throw CLI::ValidationError("--start", "one value per name, got '" + item + "'");
    (*p)[id] = v[0] * param_info(id).config_to_si;
  }
}

/// The start values pass the model's own checks, as a config's would.
void check_start(const std::string& text, const ModelConfig& model) {
  const Status st = validate_params(model.params, model.options);
  if (!st.ok()) throw CLI::ValidationError("--start", "'" + text + "' gives an invalid model: " + status_message(st));
}

/// Opens --output before any work, so that an unwritable path is not found
/// after the fit (the result used to be lost with exit code 0).
std::unique_ptr<std::ofstream> open_output(const std::string& path) {
  if (path.empty()) return nullptr;
  auto out = std::make_unique<std::ofstream>(path);
  if (!*out) throw CLI::ValidationError("--output", "cannot write '" + path + "'");
  return out;
}

int run_fit(const FitFlags& f) {
  const ConfigReader reader = ConfigReader::from_file(f.config);
  FitInput input;
  input.model = read_model_config(reader);
  input.noise = read_noise_config(reader);
  BatchFitSettings settings = read_fit_settings(reader);
  if (!f.quiet) {  // a long fit says what it is doing, on stderr
    const auto t0 = std::chrono::steady_clock::now();
    settings.progress = [t0](const std::string& what) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "wtim fit [" << static_cast<int>(s) << " s]: " << what << "\n";
    };
  }
  FitReportInputs report;
  report.config_path = f.config;
  report.data_path = f.data;
  const std::shared_ptr<const SoilLibrary> library = load_prior_library(reader, &report.notes);
  input.free = FreeParameters::parse(f.free);
  if (!f.start.empty()) {
    apply_start(f.start, &input.model.params);
    check_start(f.start, input.model);
  }
  input.prior = read_prior(reader, input.free, input.model.params, library.get());
  read_online_settings(reader);  // [online] belongs to the same file; check it too
  const MeasurementLimits limits = read_measurement_limits(reader);
  reader.reject_unknown();
  const std::unique_ptr<std::ofstream> output = open_output(f.output);

  MeasurementTable table = read_measurements_within_limits(f.data, input.model, limits);
  report.rows_read = static_cast<int>(table.rows.size());
  report.sample_lines.reserve(table.rows.size());
  input.samples = fit_samples(&table, input.noise, input.model, &report.sample_lines);
  report.rejected = table.rejected;
  report.notes.insert(report.notes.end(), table.notes.begin(), table.notes.end());
  std::vector<Measurement>().swap(table.rows);  // the samples hold what the fit needs
  for (const RejectedRow& row : table.rejected) std::cerr << "wtim fit: rejected " << row.reason << "\n";

  nlohmann::json out;
  int code = 0;
  try {
    const FitResult result = fit_batch(std::move(input), settings);
    Classification cls;
    if (library) {
      Eigen::VectorXd x(result.free.size());
      for (int i = 0; i < result.free.size(); ++i) x[i] = result.params[result.free.id(i)];
      cls = classify(*library, result.free, x, result.posterior.covariance_si);
      report.classification = &cls;
    }
    out = fit_report_json(result, report);
    for (const RejectedSample& s : result.rejected_samples) {
      std::cerr << "wtim fit: rejected " << f.data << ":" << report.sample_lines[static_cast<std::size_t>(s.index)]
                << ": the model cannot evaluate it: " << s.reason << "\n";
    }
    if (result.failed) {  // the whole report, but never as a result
      std::cerr << "wtim fit: FAILED: " << result.failure << "\n";
      code = 2;
    }
  } catch (const FitError& e) {
    out = {{"error", e.what()},
           {"samples", {{"rows_read", report.rows_read}, {"rejected_rows", table.rejected.size()}}}};
    std::cerr << "wtim fit: " << e.what() << "\n";
    code = 2;
  }
  out["provenance"] = provenance_json({f.config, {f.data}, std::nullopt});
  if (!output) {
    std::cout << out.dump(2) << "\n";
  } else if (!(*output << out.dump(2) << "\n" << std::flush)) {
    std::cerr << "wtim fit: --output: writing '" << f.output << "' failed\n";
    return 1;
  }
  return code;
}
}  // namespace

void add_fit_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("fit", "Fit soil parameters to a measurement CSV, print JSON");
  auto f = std::make_shared<FitFlags>();
  cmd->add_option("--config", f->config, "model config (TOML) with optional [noise] [priors] [fit]")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--data", f->data, "measurement CSV")->required()->check(CLI::ExistingFile);
  cmd->add_option("--free", f->free, "parameters to fit: c, phi, K or dotted config paths")->capture_default_str();
  cmd->add_option("--start", f->start, "start values NAME=VALUE,... in config units (default: the config)");
  cmd->add_option("--output", f->output, "write the JSON here instead of stdout");
  cmd->add_flag("--quiet", f->quiet, "no progress on stderr");
  cmd->callback([f, exit_code] { *exit_code = run_fit(*f); });
}

}  // namespace wtim::cli
