// wtim soil-tests: the soil from the standard soil tests (issue 6).
// Bevameter plate sinkage gives k_c, k_phi and n (two plate widths); shear
// box or ring curves give c, phi and Janosi's K or Wong's K_r, K_w.  JSON on
// stdout shaped like `wtim fit` (params["soil.k_c"].value / .std); with
// --toml FILE the [soil] table with sigma and [priors], or, with --config
// BASE, a whole config ready for `wtim compare`, `fit` and `diagnose`.
//   wtim soil-tests [--plate CSV] [--shear CSV] [--shear-law janosi|wong] [--toml FILE [--config BASE]]
#include <fstream>
#include <iostream>
#include <memory>

#include "wtim/io/provenance.h"
#include "commands.h"
#include "wtim/estimator/free_parameters.h"
#include "wtim/lab/soil_test_report.h"

namespace wtim::cli {

namespace {
struct SoilTestsFlags {
  std::string plate, shear, shear_law = "janosi", toml, base_config, priors = "c,phi,K";
};

template <typename Fit, typename Data, typename Run>
void fit_one(const char* what, const std::optional<Data>& data, Run run, std::optional<Fit>* out,
             std::vector<std::string>* errors) {
  if (!data) return;
  for (const RejectedRow& row : data->rejected) std::cerr << "wtim soil-tests: rejected " << row.reason << "\n";
  try {
    *out = run(data->rows);
  } catch (const std::invalid_argument& e) {
    errors->push_back(std::string(what) + ": " + e.what());
    std::cerr << "wtim soil-tests: " << errors->back() << "\n";
  }
}

int run_soil_tests(const SoilTestsFlags& f) {
  if (f.plate.empty() && f.shear.empty()) throw CLI::ValidationError("--plate/--shear", "give at least one test file");
  lab::SoilTestReport r;
  r.prior_params = estimator::FreeParameters::parse(f.priors, "--priors").ids();
  if (!f.plate.empty()) r.plate_data = lab::read_plate_csv(f.plate);
  if (!f.shear.empty()) r.shear_data = lab::read_shear_csv(f.shear);
  const ShearLaw law = f.shear_law == "wong" ? ShearLaw::kWong : ShearLaw::kJanosi;
  fit_one(
      "plate", r.plate_data, [](const auto& rows) { return lab::fit_plate_sinkage(rows); }, &r.plate, &r.errors);
  if (r.plate) r.plate_spread = lab::plate_trial_spread(r.plate_data->rows, &r.plate_spread_note);
  fit_one(
      "shear", r.shear_data, [law](const auto& rows) { return lab::fit_shear_test(rows, law); }, &r.shear, &r.errors);

  for (const std::string& why : lab::implausible_results(r)) {
    r.errors.push_back(why);
    std::cerr << "wtim soil-tests: " << why << "\n";
  }
  nlohmann::json out = lab::soil_tests_json(r);
  std::vector<std::string> data;
  for (const std::string& path : {f.plate, f.shear}) {
    if (!path.empty()) data.push_back(path);
  }
  out["provenance"] = provenance_json({f.base_config, data, std::nullopt});
  if (!f.toml.empty() && !r.errors.empty()) {
    std::cerr << "wtim soil-tests: --toml '" << f.toml << "' not written: the fit is not a result (see errors)\n";
  } else if (!f.toml.empty()) {
    const std::string text =
        f.base_config.empty() ? lab::soil_toml_snippet(r) : lab::soil_config_from_base(r, f.base_config);
    std::ofstream file(f.toml);
    if (!(file << text)) throw std::runtime_error("cannot write '" + f.toml + "'");
    out["toml"] = f.toml;
  }
  std::cout << out.dump(2) << "\n";
  const bool any = r.plate || r.shear;
  return any && r.errors.empty() ? 0 : 2;
}
}  // namespace

void add_soil_tests_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "soil-tests", "Soil parameters with sigma from bevameter plate-sinkage and shear-box / shear-ring tests (JSON)");
  auto f = std::make_shared<SoilTestsFlags>();
  cmd->add_option("--plate", f->plate,
                  "plate-sinkage CSV: plate_width_m, sinkage_m, pressure_Pa[, pressure_std_Pa, test]")
      ->check(CLI::ExistingFile);
  cmd->add_option("--shear", f->shear,
                  "shear CSV: normal_stress_Pa, shear_displacement_m, shear_stress_Pa[, shear_stress_std_Pa, test]")
      ->check(CLI::ExistingFile);
  cmd->add_option("--shear-law", f->shear_law, "law of the shear curves")
      ->capture_default_str()
      ->check(CLI::IsMember({"janosi", "wong"}));
  cmd->add_option("--toml", f->toml, "write the [soil] table with sigma and [priors] here");
  cmd->add_option("--config", f->base_config,
                  "with --toml: write this config with the fitted [soil] instead of a snippet")
      ->check(CLI::ExistingFile);
  cmd->add_option("--priors", f->priors, "parameters that get a [priors] entry (c, phi, K or dotted paths)")
      ->capture_default_str();
  cmd->callback([f, exit_code] { *exit_code = run_soil_tests(*f); });
}

}  // namespace wtim::cli
