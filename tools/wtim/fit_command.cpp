// wtim fit: batch soil-parameter fit of a measurement CSV (issue 3), as JSON.
//   wtim fit --config FILE --data CSV [--free c,phi,K] [--start c=1000,phi=30,K=0.01]
#include <chrono>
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
  std::string config, data, free = estimator::kDefaultFreeList, start, output;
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

api::FitJob fit(const FitFlags& f) {
  api::FitRequest request;
  request.data = {f.data, std::nullopt};
  request.free = f.free;
  request.start = parse_start(f.start);
  request.argument_prefix = "--";
  if (!f.quiet) {  // a long fit says what it is doing, on stderr
    const auto t0 = std::chrono::steady_clock::now();
    request.progress = [t0](const std::string& what) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cerr << "wtim fit [" << static_cast<int>(s) << " s]: " << what << "\n";
    };
  }
  try {
    return api::run_fit_job(ConfigReader::from_file(f.config), request);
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
  }
  job.report["provenance"] = provenance_json({f.config, {f.data}, std::nullopt});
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
