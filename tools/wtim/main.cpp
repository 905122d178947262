// wtim: evaluate the wheel-terrain model, sweep it, benchmark it.
#include <iostream>

#include "commands.h"
#include "wtim/config/config_reader.h"
#include "wtim/estimator/solver_logging.h"
#include "wtim/io/provenance.h"

int main(int argc, char** argv) {
  wtim::estimator::init_solver_logging(argv[0]);
  CLI::App app{"wtim: the wheel-terrain interaction model (WTIM) on the command line"};
  app.set_version_flag("--version", wtim::version_string());
  app.require_subcommand(1);
  int exit_code = 0;
  wtim::cli::add_eval_command(app, &exit_code);
  wtim::cli::add_sweep_command(app, &exit_code);
  wtim::cli::add_bench_command(app, &exit_code);
  wtim::cli::add_fit_command(app, &exit_code);
  wtim::cli::add_compare_command(app, &exit_code);
  wtim::cli::add_diagnose_command(app, &exit_code);
  wtim::cli::add_soil_tests_command(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const wtim::ConfigError& e) {
    std::cerr << "wtim: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "wtim: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}
