// wtim fit: batch soil-parameter fit of a measurement CSV (issue 3), as JSON.
//   wtim fit --config FILE --data CSV [--free c,phi,K] [--start c=1000,phi=30,K=0.01]
// A joint fit of several datasets that share parameters (issue 15):
//   wtim fit --config A.toml --data a.csv --config B.toml --data b.csv --shared 'soil.*'
#include <chrono>
#include <functional>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_values.h"
#include "commands.h"
#include "wtim/api/fit_job.h"
#include "wtim/io/provenance.h"

namespace wtim::cli {

namespace {
struct FitFlags {
  std::vector<std::string> configs, data;
  std::string free = estimator::kDefaultFreeList, shared, start, output;
  bool quiet = false;
};

/// "--start c=1000,phi=30": start values in config units, by name.
std::vector<std::pair<std::string, double>> parse_start(const std::string& text) {
  std::vector<std::pair<std::string, double>> out;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw CLI::ValidationError("--start",
                                 "expects NAME=VALUE,... with c, phi, K or dotted paths, got '" + item + "'");
    }
    const std::vector<double> v = parse_list("--start", item.substr(eq + 1));
    if (v.size() != 1) throw CLI::ValidationError("--start", "one value per name, got '" + item + "'");
    out.emplace_back(item.substr(0, eq), v[0]);
  }
  return out;
}

/// Opens --output before any work, so that an unwritable path is not found
/// after the fit (the result used to be lost with exit code 0).
std::unique_ptr<std::ofstream> open_output(const std::string& path) {
  if (path.empty()) return nullptr;
  auto out = std::make_unique<std::ofstream>(path);
  if (!*out) throw CLI::ValidationError("--output", "cannot write '" + path + "'");
  return out;
}

std::function<void(const std::string&)> progress(const FitFlags& f) {
  if (f.quiet) return {};
  const auto t0 = std::chrono::steady_clock::now();  // a long fit says what it is doing, on stderr
  return [t0](const std::string& what) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cerr << "wtim fit [" << static_cast<int>(s) << " s]: " << what << "\n";
  };
}

api::FitJob fit_one(const FitFlags& f) {
  api::FitRequest request;
  request.data = {f.data.front(), std::nullopt};
  request.free = f.free;
  request.start = parse_start(f.start);
  request.argument_prefix = "--";
  request.progress = progress(f);
  return api::run_fit_job(ConfigReader::from_file(f.configs.front()), request);
}

api::FitJob fit_joint(const FitFlags& f) {
  api::JointFitRequest request;
  for (const std::string& d : f.data) request.data.push_back({d, std::nullopt});
  request.free = f.free;
  request.shared = f.shared;
  request.start = parse_start(f.start);
  request.argument_prefix = "--";
  request.progress = progress(f);
  std::vector<ConfigReader> readers;
  for (const std::string& c : f.configs) readers.push_back(ConfigReader::from_file(c));
  return api::run_joint_fit_job(readers, request);
}

/// One pair: the single fit.  Several: the joint fit, which needs --shared.
api::FitJob fit(const FitFlags& f) {
  if (f.configs.size() != f.data.size()) {
    throw CLI::ValidationError("--config/--data", std::to_string(f.configs.size()) + " --config and " +
                                                      std::to_string(f.data.size()) +
                                                      " --data: give one --config per --data, in the same order");
  }
  const bool joint = f.data.size() > 1;
  if (joint && f.shared.empty()) {
    throw CLI::ValidationError("--shared", "several --data need --shared: which parameters are one for all "
                                           "datasets (e.g. --shared 'soil.*'); the others are each dataset's own");
  }
  if (!joint && !f.shared.empty()) {
    throw CLI::ValidationError("--shared", "needs at least two --data/--config pairs to share parameters between");
  }
  try {
    return joint ? fit_joint(f) : fit_one(f);
  } catch (const api::RequestError& e) {
    throw CLI::ValidationError(e.what());
  }
}

int run_fit(const FitFlags& f) {
  const std::unique_ptr<std::ofstream> output = open_output(f.output);
  api::FitJob job = fit(f);
  for (const RejectedRow& r : job.rejections) std::cerr << "wtim fit: rejected " << r.reason << "\n";
  if (job.report.contains("error")) {
    std::cerr << "wtim fit: " << job.report["error"].get<std::string>() << "\n";
  } else if (job.failed) {  // the whole report, but never as a result
    std::cerr << "wtim fit: FAILED: " << job.report.value("failure", std::string("the solve failed")) << "\n";
  } else if (job.report.contains("agreement")) {
    std::cerr << "wtim fit: " << job.report["agreement"]["verdict"].get<std::string>() << "\n";
  }
  job.report["provenance"] = provenance_json({f.configs.front(), f.data, std::nullopt});
  if (job.report.contains("datasets")) {  // a joint fit: each dataset's own files
    for (std::size_t d = 0; d < job.report["datasets"].size(); ++d) {
      job.report["datasets"][d]["provenance"] = provenance_json({f.configs[d], {f.data[d]}, std::nullopt});
    }
  }
  if (!output) {
    std::cout << job.report.dump(2) << "\n";
  } else if (!(*output << job.report.dump(2) << "\n" << std::flush)) {
    std::cerr << "wtim fit: --output: writing '" << f.output << "' failed\n";
    return 1;
  }
  return job.failed ? 2 : 0;
}
}  // namespace

void add_fit_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("fit", "Fit soil parameters to a measurement CSV, print JSON");
  auto f = std::make_shared<FitFlags>();
  cmd->add_option("--config", f->configs,
                  "model config (TOML) with optional [noise] [priors] [fit]; one per --data, in order")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--data", f->data, "measurement CSV; several make a joint fit (with --shared)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--shared", f->shared,
                  "joint fit: the free parameters one for all datasets (names, dotted paths, prefixes such as soil.*)");
  cmd->add_option("--free", f->free, "parameters to fit: c, phi, K or dotted config paths")->capture_default_str();
  cmd->add_option("--start", f->start, "start values NAME=VALUE,... in config units (default: the config)");
  cmd->add_option("--output", f->output, "write the JSON here instead of stdout");
  cmd->add_flag("--quiet", f->quiet, "no progress on stderr");
  cmd->callback([f, exit_code] { *exit_code = run_fit(*f); });
}

}  // namespace wtim::cli
