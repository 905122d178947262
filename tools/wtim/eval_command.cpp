// wtim eval: one wheel, at a given load (equilibrium) or sinkage, as JSON.
#include <iostream>
#include <memory>

#include "wtim/io/provenance.h"
#include "cli_values.h"
#include "commands.h"
#include "wtim/api/config_priors.h"
#include "wtim/config/model_config.h"
#include "wtim/equilibrium.h"
#include "wtim/io/wheel_record.h"

namespace wtim::cli {

namespace {
struct EvalFlags {
  std::string config;
  double load_N = 0.0;
  double sinkage_m = 0.0;
  double slip = 0.0;
  double slip_angle_deg = 0.0;
};

int run_eval(const EvalFlags& f, bool by_load) {
  const ModelConfig cfg = api::load_model_config_with_estimator_tables(f.config);
  WheelOutput<double> out;
  Status st;
  if (by_load) {
    EquilibriumResult eq;
    st = solve_equilibrium(cfg.params, cfg.options, f.load_N, f.slip, f.slip_angle_deg * kDegToRad, {}, &eq);
    out = eq.output;
  } else {
    st = evaluate_at_sinkage(cfg.params, cfg.options, f.sinkage_m, f.slip, f.slip_angle_deg * kDegToRad, &out);
  }
  nlohmann::json record = wheel_record_json(out, st);
  record["provenance"] = provenance_json({f.config, {}, std::nullopt});
  std::cout << record.dump(2) << "\n";
  return st.ok() ? 0 : 2;
}
}  // namespace

void add_eval_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("eval", "Evaluate one wheel and print a JSON object");
  auto f = std::make_shared<EvalFlags>();
  cmd->add_option("--config", f->config, "model config (TOML)")->required()->check(CLI::ExistingFile);
  CLI::Option* load = cmd->add_option("--load", f->load_N, "wheel load W [N]: solve the equilibrium F_z = W")
                          ->check(finite_number());
  CLI::Option* sinkage =
      cmd->add_option("--sinkage", f->sinkage_m, "sinkage at the wheel centre [m]")->check(finite_number());
  load->excludes(sinkage);
  cmd->add_option("--slip", f->slip, "slip ratio s in [-1, 1] (eq 20)")->capture_default_str()->check(finite_number());
  cmd->add_option("--slip-angle", f->slip_angle_deg, "slip angle beta [deg]")
      ->capture_default_str()
      ->check(finite_number());
  cmd->callback([f, load, sinkage, exit_code] {
    if (load->count() == 0 && sinkage->count() == 0) {
      throw CLI::RequiredError("eval: one of --load or --sinkage");
    }
    *exit_code = run_eval(*f, load->count() > 0);
  });
}

}  // namespace wtim::cli
