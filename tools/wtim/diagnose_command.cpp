// wtim diagnose: fit the config's model, show where it fails, score every
// candidate effect by k-fold cross-validation, recommend one or none, and
// report the error after adding it (issue 6).  JSON on stdout; progress on
// stderr; with --out DIR, report.json, residuals.csv and (when Python with
// matplotlib is available) an HTML report with plots.
//   wtim diagnose --config FILE --data CSV [--free c,phi,K] [--folds 5] [--out DIR]
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "wtim/io/provenance.h"
#include "commands.h"
#include "config_priors.h"
#include "wtim/config/model_config.h"
#include "wtim/estimator/estimator_config.h"
#include "wtim/io/measurement_csv.h"
#include "wtim/lab/html_report.h"
#include "wtim/lab/report_json.h"

namespace wtim::cli {

namespace {
struct DiagnoseFlags {
  std::string config, data, free = estimator::kDefaultFreeList, candidates, out, python = "/usr/bin/python3";
  int folds = 5;
  unsigned seed = 1;
  bool quiet = false;
};

/// One row per sample: inputs, measured, baseline and after predictions.
void write_residuals_csv(const std::string& path, const lab::DiagnoseResult& r) {
  std::ofstream o(path);
  o << "slip,slip_angle_deg,load_N,status_baseline,status_after";
  for (const char* c : kChannelColumns) o << ",measured_" << c << ",sigma_" << c << ",baseline_" << c << ",after_" << c;
  o << "\n";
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
    o << "\n";
  }
}

/// --out DIR is created and written to before the run, not found unwritable
/// after a minute of fits (issue 14, item 7).
void check_out_dir(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw CLI::ValidationError("--out", "cannot create '" + dir + "': " + ec.message());
  const std::string probe = dir + "/.wtim_diagnose_probe";
  if (!std::ofstream(probe)) throw CLI::ValidationError("--out", "cannot write into '" + dir + "'");
  std::filesystem::remove(probe, ec);
}

int run_diagnose(const DiagnoseFlags& f) {
  check_out_dir(f.out);
  const ConfigReader reader = ConfigReader::from_file(f.config);
  const ModelConfig model = read_model_config(reader);
  const estimator::NoiseConfig noise = estimator::read_noise_config(reader);
  lab::DiagnoseSettings settings;
  std::vector<std::string> notes;
  settings.prior = read_config_priors(reader, model.params, &notes);  // as wtim fit reads [priors]
  settings.fit = estimator::read_fit_settings(reader);
  estimator::read_online_settings(reader);
  const MeasurementLimits limits = estimator::read_measurement_limits(reader);
  reader.reject_unknown();
  settings.free_list = f.free;
  settings.folds = f.folds;
  settings.seed = f.seed;
  std::istringstream names(f.candidates);
  for (std::string name; std::getline(names, name, ',');) {
    if (!lab::find_effect(name)) throw CLI::ValidationError("--candidates", "unknown effect '" + name + "'");
    settings.candidates.push_back(name);
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (!f.quiet) {
    settings.progress = [t0](const std::string& what) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "wtim diagnose [" << static_cast<int>(s) << " s]: " << what << "\n";
    };
  }

  MeasurementTable table = read_measurements_within_limits(f.data, model, limits);
  const std::vector<estimator::FitSample> samples = fit_samples(&table, noise, model);
  for (const RejectedRow& row : table.rejected) std::cerr << "wtim diagnose: rejected " << row.reason << "\n";

  nlohmann::json out;
  int code = 0;
  lab::DiagnoseResult result;
  try {
    result = lab::diagnose(model, noise, samples, settings);
    out = lab::diagnose_json(result);
    out["rejected_rows"] = table.rejected.size();
    out["notes"] = notes;
  } catch (const estimator::FitError& e) {
    out = {{"error", e.what()}, {"rows_read", table.rows.size()}, {"rejected_rows", table.rejected.size()}};
    std::cerr << "wtim diagnose: " << e.what() << "\n";
    code = 2;
  }
  out["provenance"] = provenance_json({f.config, {f.data}, static_cast<unsigned long long>(f.seed)});
  std::cout << out.dump(2) << "\n";
  if (!f.out.empty() && code == 0) {
    if (!(std::ofstream(f.out + "/report.json") << out.dump(2) << "\n")) {
      std::cerr << "wtim diagnose: --out: writing '" << f.out << "/report.json' failed\n";
      return 1;
    }
    write_residuals_csv(f.out + "/residuals.csv", result);
    std::string error;
    if (!lab::write_html_report(f.out, f.python, &error))
      std::cerr << "wtim diagnose: no HTML report: " << error << "\n";
    if (!f.quiet) std::cerr << "wtim diagnose: report in " << f.out << "\n";
  }
  return code;
}
}  // namespace

void add_diagnose_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("diagnose", "Fit, find where the model fails, rank candidate effects (JSON)");
  auto f = std::make_shared<DiagnoseFlags>();
  cmd->add_option("--config", f->config, "model config (TOML), optional [noise] [priors] [fit]")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--data", f->data, "measurement CSV")->required()->check(CLI::ExistingFile);
  cmd->add_option("--free", f->free, "baseline's free parameters, as for wtim fit")->capture_default_str();
  cmd->add_option("--folds", f->folds, "k of the k-fold cross-validation")
      ->capture_default_str()
      ->check(CLI::Range(2, 20));
  cmd->add_option("--seed", f->seed, "seed of the fold assignment")->capture_default_str();
  cmd->add_option("--candidates", f->candidates, "comma-separated effects to try (default: all not enabled)");
  cmd->add_option("--out", f->out, "folder for report.json, residuals.csv and report.html");
  cmd->add_option("--python", f->python, "Python with matplotlib for the HTML report")->capture_default_str();
  cmd->add_flag("--quiet", f->quiet, "no progress on stderr");
  cmd->callback([f, exit_code] { *exit_code = run_diagnose(*f); });
}

}  // namespace wtim::cli
