// wtim compare: the model at the config's parameters against a measurement
// CSV, without fitting: the error table by channel and regime, R^2 (eq 44)
// and the residual structure (issue 6, the quick path of the model lab).
//   wtim compare --config FILE --data CSV [--json]
#include <iostream>
#include <memory>

#include "wtim/io/provenance.h"
#include "commands.h"
#include "config_priors.h"
#include "wtim/config/model_config.h"
#include "wtim/estimator/estimator_config.h"
#include "wtim/io/measurement_csv.h"
#include "wtim/lab/report_json.h"

namespace wtim::cli {

namespace {
struct CompareFlags {
  std::string config, data;
  bool json = false;
};

int run_compare(const CompareFlags& f) {
  estimator::NoiseConfig noise;
  MeasurementLimits limits;
  const ModelConfig model = load_model_config_with_estimator_tables(f.config, &noise, &limits);  // [priors] etc. checked

  const MeasurementTable table = read_measurements_within_limits(f.data, model, limits);
  for (const RejectedRow& row : table.rejected) std::cerr << "wtim compare: rejected " << row.reason << "\n";
  std::vector<estimator::FitSample> samples;
  for (const Measurement& m : table.rows) samples.push_back(estimator::to_fit_sample(m));
  if (samples.empty()) {
    std::cerr << "wtim compare: no usable rows in '" << f.data << "'\n";
    return 2;
  }
  lab::resolve_sigmas_without_fit(noise, &samples);
  const std::vector<lab::SampleEvaluation> eval = lab::evaluate_samples(model, samples);
  const lab::ResidualAnalysis a = lab::analyse_residuals(samples, eval, model.params.radius_m());
  if (f.json) {
    nlohmann::json out = lab::analysis_json(a);
    out["rejected_rows"] = table.rejected.size();
    out["provenance"] = provenance_json({f.config, {f.data}, std::nullopt});
    std::cout << out.dump(2) << "\n";
  } else {
    lab::print_error_table(std::cout, a);
  }
  return a.evaluated > 0 ? 0 : 2;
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
