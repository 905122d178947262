// Loads a config, solves the load equilibrium and prints the JSON record;
// then compares the model with one measurement through wtim::api, as the
// `wtim compare` command and the Python package do.
#include <iostream>

#include "wtim/api/compare_job.h"
#include "wtim/config/model_config.h"
#include "wtim/equilibrium.h"
#include "wtim/io/wheel_record.h"

int main(int argc, char** argv) {
  if (argc != 2) return 64;
  const wtim::ModelConfig c = wtim::load_model_config(argv[1]);
  wtim::EquilibriumResult r;
  const wtim::Status st = wtim::solve_equilibrium(c.params, c.options, 64.68, 0.3, 0.1, {}, &r);
  std::cout << wtim::wheel_record_json(r.output, st).dump() << "\n";
  const wtim::api::CompareJob job = wtim::api::run_compare_job(
      wtim::ConfigReader::from_file(argv[1]), {"inline", std::string("slip,slip_angle_deg,load_N,drawbar_N\n0.3,0,64.68,5\n")});
  std::cout << "api: " << job.analysis.evaluated << " of " << job.samples.size() << " rows evaluated\n";
  return st.ok() && r.output.wrench.force_N.x() > 0.0 && job.analysis.evaluated == 1 ? 0 : 1;
}
