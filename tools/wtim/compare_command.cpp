// wtim compare: the model at the config's parameters against a measurement
// CSV, without fitting: the error table by channel and regime, R^2 (eq 44)
// and the residual structure (issue 6, the quick path of the model lab).
//   wtim compare --config FILE --data CSV [--json]
#include <iostream>
#include <memory>

#include "commands.h"
#include "wtim/api/compare_job.h"
#include "wtim/io/provenance.h"
#include "wtim/lab/report_json.h"

namespace wtim::cli {

namespace {
struct CompareFlags {
  std::string config, data;
  bool json = false;
};

int run_compare(const CompareFlags& f) {
  const api::CompareJob job = api::run_compare_job(ConfigReader::from_file(f.config), {f.data, std::nullopt});
  for (const RejectedRow& row : job.rejected) std::cerr << "wtim compare: rejected " << row.reason << "\n";
  if (job.samples.empty()) {
    std::cerr << "wtim compare: no usable rows in '" << f.data << "'\n";
    return 2;
  }
  if (f.json) {
    nlohmann::json out = lab::analysis_json(job.analysis);
    out["rejected_rows"] = job.rejected.size();
    out["provenance"] = provenance_json({f.config, {f.data}, std::nullopt});
    std::cout << out.dump(2) << "\n";
  } else {
    lab::print_error_table(std::cout, job.analysis);
  }
  return job.analysis.evaluated > 0 ? 0 : 2;
}
}  // namespace

void add_compare_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("compare", "Model at the config's parameters vs a measurement CSV: error table");
  auto f = std::make_shared<CompareFlags>();
  cmd->add_option("--config", f->config, "model config (TOML), optional [noise] [priors] [fit]")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--data", f->data, "measurement CSV")->required()->check(CLI::ExistingFile);
  cmd->add_flag("--json", f->json, "print the report as JSON instead of the table");
  cmd->callback([f, exit_code] { *exit_code = run_compare(*f); });
}

}  // namespace wtim::cli
