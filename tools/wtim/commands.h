// The `wtim` subcommands.  Each registers its flags on a CLI11 app and runs
// against the libraries; main.cpp only wires them together.
#pragma once

#include <CLI/CLI.hpp>

namespace wtim::cli {

void add_eval_command(CLI::App& app, int* exit_code);
void add_sweep_command(CLI::App& app, int* exit_code);
void add_bench_command(CLI::App& app, int* exit_code);
void add_fit_command(CLI::App& app, int* exit_code);
void add_compare_command(CLI::App& app, int* exit_code);
void add_diagnose_command(CLI::App& app, int* exit_code);
void add_soil_tests_command(CLI::App& app, int* exit_code);

}  // namespace wtim::cli
