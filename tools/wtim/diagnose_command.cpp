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

#include "commands.h"
#include "wtim/api/diagnose_job.h"
#include "wtim/io/provenance.h"

namespace wtim::cli {

namespace {
struct DiagnoseFlags {
  std::string config, data, free = estimator::kDefaultFreeList, candidates, out, python = "/usr/bin/python3", reference;
  int folds = 5;
  unsigned seed = 1;
  bool quiet = false;
};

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

api::DiagnoseRequest request_of(const DiagnoseFlags& f) {
  api::DiagnoseRequest request;
  request.data = {f.data, std::nullopt};
  request.free = f.free;
  request.folds = f.folds;
  request.seed = f.seed;
  request.argument_prefix = "--";
  std::istringstream names(f.candidates);
  for (std::string name; std::getline(names, name, ',');) request.candidates.push_back(name);
  request.reference = f.reference;
  if (!f.quiet) {
    const auto t0 = std::chrono::steady_clock::now();
    request.progress = [t0](const std::string& what) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "wtim diagnose [" << static_cast<int>(s) << " s]: " << what << "\n";
    };
  }
  return request;
}

int run_diagnose(const DiagnoseFlags& f) {
  check_out_dir(f.out);
  api::DiagnoseJob job;
  try {
    job = api::run_diagnose_job(ConfigReader::from_file(f.config), request_of(f));
  } catch (const api::RequestError& e) {
    throw CLI::ValidationError(e.what());
  }
  for (const RejectedRow& r : job.rejections) std::cerr << "wtim diagnose: rejected " << r.reason << "\n";
  if (job.failed) std::cerr << "wtim diagnose: " << job.report["error"].get<std::string>() << "\n";
  job.report["provenance"] = provenance_json({f.config, {f.data}, static_cast<unsigned long long>(f.seed)});
  std::cout << job.report.dump(2) << "\n";
  if (job.failed) return 2;
  if (!f.out.empty()) {
    std::string error, note;
    if (!api::write_diagnose_report(f.out, job, f.python, &error, &note)) {
      std::cerr << "wtim diagnose: --out: " << error << "\n";
      return 1;
    }
    if (!note.empty()) std::cerr << "wtim diagnose: " << note << "\n";
    if (!f.quiet) std::cerr << "wtim diagnose: report in " << f.out << "\n";
  }
  return 0;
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
  cmd->add_option("--candidates", f->candidates,
                  "comma-separated effects to try (default: all not enabled): " + api::candidate_names());
  cmd->add_option("--out", f->out, "folder for report.json, residuals.csv and report.html");
  cmd->add_option("--reference", f->reference,
                  "JSON of a `wtim fit` of the same soil (another wheel): its soil and covariance are the prior, "
                  "so that the lab looks for what differs")
      ->check(CLI::ExistingFile);
  cmd->add_option("--python", f->python, "Python with matplotlib for the HTML report")->capture_default_str();
  cmd->add_flag("--quiet", f->quiet, "no progress on stderr");
  cmd->callback([f, exit_code] { *exit_code = run_diagnose(*f); });
}

}  // namespace wtim::cli
