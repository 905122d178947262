// wtim bench: ns per evaluation and per equilibrium solve at the configured
// grid, against the converged adaptive reference measured in the same run.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "wtim/api/config_priors.h"
#include "wtim/io/provenance.h"
#include "embedded_default.h"
#include "wtim/adaptive_reference.h"
#include "wtim/config/model_config.h"
#include "wtim/io/status_message.h"

namespace wtim::cli {

namespace {
struct BenchFlags {
  std::string config;
  int iterations = 20000;
  double load_N = kEmbeddedDefaultLoad_N;
  double slip = 0.3;
  double slip_angle_deg = 8.0;
};

/// The reference runs this many times, whatever --iterations is.
constexpr int kReferenceEvaluations = 5;
constexpr int kReferenceSolves = 1;
constexpr int kBatches = 5;

template <typename F>
double median_ns_per_call(int calls_per_batch, const F& f) {
  std::array<double, kBatches> ns{};
  for (double& t : ns) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < calls_per_batch; ++i) f();
    const auto stop = std::chrono::steady_clock::now();
    t = std::chrono::duration<double, std::nano>(stop - start).count() / calls_per_batch;
  }
  std::sort(ns.begin(), ns.end());
  return ns[kBatches / 2];
}

void check(const Status& st) {
  if (!st.ok()) throw std::runtime_error("bench case failed: " + status_message(st));
}

double relative_difference(const Wrench<double>& a, const Wrench<double>& ref, double radius_m) {
  const Wrench6 d = to_vector(a) - to_vector(ref);
  const double scale = ref.force_N.norm() + ref.moment_Nm.norm() / radius_m;
  return (d.head<3>().norm() + d.tail<3>().norm() / radius_m) / scale;
}

nlohmann::json run_bench(const BenchFlags& f) {
  const ModelConfig cfg =
      f.config.empty() ? embedded_default_config() : api::load_model_config_with_estimator_tables(f.config);
  const Params<double>& p = cfg.params;
  const ModelOptions& opt = cfg.options;
  const double beta = f.slip_angle_deg * kDegToRad;
  EquilibriumResult eq;
  check(solve_equilibrium(p, opt, f.load_N, f.slip, beta, {}, &eq));
  const double h = eq.output.sinkage_m;

  WheelOutput<double> out, ref;
  volatile double sink = 0.0;  // keeps the timed calls from being optimised away
  const double eval_ns = median_ns_per_call(std::max(1, f.iterations / kBatches), [&] {
    evaluate_at_sinkage(p, opt, h, f.slip, beta, &out);
    sink = sink + out.wrench.force_N.x();
  });
  const double solve_ns = median_ns_per_call(std::max(1, f.iterations / (10 * kBatches)), [&] {
    EquilibriumResult r;
    solve_equilibrium(p, opt, f.load_N, f.slip, beta, {}, &r);
    sink = sink + r.output.sinkage_m;
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kReferenceEvaluations; ++i) check(evaluate_reference_at_sinkage(p, opt, h, f.slip, beta, &ref));
  const auto t1 = std::chrono::steady_clock::now();
  EquilibriumResult ref_eq;
  for (int i = 0; i < kReferenceSolves; ++i) {
    check(solve_equilibrium(p, opt, f.load_N, f.slip, beta, {}, &ref_eq, AdaptiveReferenceAtSinkage{}));
  }
  const auto t2 = std::chrono::steady_clock::now();
  const double ref_eval_ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / kReferenceEvaluations;
  const double ref_solve_ns = std::chrono::duration<double, std::nano>(t2 - t1).count() / kReferenceSolves;
  check(evaluate_at_sinkage(p, opt, h, f.slip, beta, &out));

  nlohmann::json j;
  j["eval_ns"] = eval_ns;
  j["solve_ns"] = solve_ns;
  j["reference_eval_ns"] = ref_eval_ns;
  j["reference_solve_ns"] = ref_solve_ns;
  j["speedup"] = ref_eval_ns / eval_ns;
  j["solve_speedup"] = ref_solve_ns / solve_ns;
  j["relative_error"] = relative_difference(out.wrench, ref.wrench, p.radius_m());
  j["solve_sinkage_difference_m"] = std::abs(eq.output.sinkage_m - ref_eq.output.sinkage_m);
  j["solve_evaluations"] = eq.evaluations;
  j["grid"] = {opt.grid.theta_nodes, opt.grid.y_nodes};
  j["case"] = {{"config", f.config.empty() ? std::string("embedded default: ") + kEmbeddedDefaultName : f.config},
               {"load_N", f.load_N},
               {"slip", f.slip},
               {"slip_angle_deg", f.slip_angle_deg},
               {"sinkage_m", h}};
  j["iterations"] = f.iterations;
  j["reference_runs"] = {{"evaluations", kReferenceEvaluations}, {"solves", kReferenceSolves}};
  j["provenance"] = provenance_json({f.config, {}, std::nullopt});
  return j;
}
}  // namespace

void add_bench_command(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("bench", "Time the evaluator and the equilibrium against the reference");
  auto f = std::make_shared<BenchFlags>();
  cmd->add_option("--iterations", f->iterations, "timed evaluations (the reference runs a fixed 5 times)")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  cmd->add_option("--config", f->config, "model config (default: the embedded one)")->check(CLI::ExistingFile);
  cmd->add_option("--load", f->load_N, "wheel load [N]")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--slip", f->slip, "slip ratio")->check(CLI::Range(-1.0, 1.0))->capture_default_str();
  cmd->add_option("--slip-angle", f->slip_angle_deg, "slip angle [deg]")->capture_default_str();
  cmd->callback([f, exit_code] {
    std::cout << run_bench(*f).dump(2) << "\n";
    *exit_code = 0;
  });
}

}  // namespace wtim::cli
