// The estimator's speed and accuracy (issue 3).
//   build/bin/bench_estimator                  speed: BM_OnlineUpdate200, BM_BatchFit1000, and the
//                                              node's fast path: BM_FeedForwardTableBuild, BM_FeedForwardLookup
//   build/bin/bench_estimator --accuracy       the three-soil table (markdown)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "accuracy_case.h"
#include "feed_forward_estimate.h"
#include "online_stream.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/feed_forward_table.h"
#include "wtim/estimator/linearized_baseline.h"
#include "wtim/estimator/sample_cost.h"

#include <memory>

namespace {

using namespace wtim;
using namespace wtim::estimator;

constexpr double kSampleInterval_s = 0.1;  ///< 10 Hz samples while driving

FitInput fit_input(const test::AccuracyCase& c, const ModelConfig& truth, const std::vector<FitSample>& samples) {
  FitInput in;
  in.model = test::generic_start(truth, c.shear_param);
  in.free = FreeParameters::parse(c.free);
  in.prior = weak_prior(in.free, in.model.params);
  in.samples = samples;
  return in;
}

// One online update (innovation check + budgeted solve) with a full
// 200-sample window, 10 new samples since the last one.  Arg 1 is the
// estimator's grid (0: the config's [8, 4]; 1: [4, 2], the data stay [8, 4]).
void BM_OnlineUpdate200(benchmark::State& state) {
  const test::AccuracyCase c = test::accuracy_cases()[static_cast<std::size_t>(state.range(0))];
  const ModelConfig truth = test::paper_config(c.file);
  const std::vector<FitSample> stream =
      test::shuffled_stream(truth, test::accuracy_spec(c, 1), 20, 0.0, kSampleInterval_s);
  OnlineEstimator est;
  ModelConfig start = test::generic_start(truth, c.shear_param);
  if (state.range(1) != 0) start.options.grid = GridSize{4, 2};
  const FreeParameters free = FreeParameters::parse(c.free);
  est.init(start, free, weak_prior(free, start.params), NoiseConfig{}, test::iteration_bounded_settings());
  // The drive repeats the stream with time moving on: a wrapped stream with
  // its old time stamps would be gated out (time not increasing) but for one
  // sample per lap, and fill the window with copies of it.
  const double lap_s = kSampleInterval_s * static_cast<double>(stream.size());
  std::size_t next = 0;
  const auto feed_until_due = [&] {
    while (!est.solve_due()) {
      FitSample s = stream[next % stream.size()];
      s.time_s += lap_s * static_cast<double>(next / stream.size());
      ++next;
      if (est.push(s) != PushResult::kAccepted) state.SkipWithError("a stream sample was gated out");
    }
  };
  for (int warm = 0; warm < 30; ++warm) {  // converge and fill the window first
    feed_until_due();
    est.update();
  }
  double updates = 0.0, trusted = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    feed_until_due();
    state.ResumeTiming();
    benchmark::DoNotOptimize(est.update());
    state.PauseTiming();
    updates += 1.0;
    trusted += est.estimate().trusted() ? 1.0 : 0.0;
    state.ResumeTiming();
  }
  state.counters["window"] = est.estimate().window_samples;
  state.counters["trusted_fraction"] = trusted / updates;
  state.counters["iterations"] = est.estimate().iterations;
  state.counters["jacobians"] = est.estimate().jacobian_evaluations;
  state.counters["ceres_ms"] = 1e3 * est.estimate().solver_time_s;
  state.SetLabel(c.name + (state.range(1) != 0 ? ", grid [4, 2]" : ""));
}
BENCHMARK(BM_OnlineUpdate200)
    ->ArgsProduct({{0, 1, 2}, {0}})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

// A batch fit of 1000 samples from the generic start.
void BM_BatchFit1000(benchmark::State& state) {
  const test::AccuracyCase c = test::accuracy_cases()[static_cast<std::size_t>(state.range(0))];
  const ModelConfig truth = test::paper_config(c.file);
  test::SyntheticSpec spec = test::accuracy_spec(c, 1);
  spec.loads_N = {c.loads_N[0], 0.5 * (c.loads_N[0] + c.loads_N[1]), c.loads_N[1], 0.5 * (c.loads_N[1] + c.loads_N[2]),
                  c.loads_N[2]};
  spec.slips.clear();
  for (int i = 0; i < 200; ++i) spec.slips.push_back(0.05 + 0.75 * i / 199.0);
  const FitInput in = fit_input(c, truth, test::synthetic_run(truth, spec).samples);
  int iterations = 0;
  for (auto _ : state) {
    const FitResult r = fit_batch(in);
    iterations = r.total_iterations;
    benchmark::DoNotOptimize(r.params.values.data());
  }
  state.counters["samples"] = static_cast<double>(in.samples.size());
  state.counters["iterations"] = iterations;
  state.SetLabel(c.name);
}
BENCHMARK(BM_BatchFit1000)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(3);

// One sample's residual and Jacobian (the unit of every solver iteration),
// against the residual alone.
void BM_SampleCost(benchmark::State& state) {
  const test::AccuracyCase c = test::accuracy_cases()[static_cast<std::size_t>(state.range(0))];
  const ModelConfig truth = test::paper_config(c.file);
  const std::vector<FitSample> samples = test::synthetic_run(truth, test::accuracy_spec(c, 1)).samples;
  const FreeParameters free = FreeParameters::parse(c.free);
  std::unique_ptr<ceres::CostFunction> cost(make_sample_cost(truth.params, truth.options, free, samples[5], {}));
  std::array<double, kMaxFreeParams> theta{};
  for (int i = 0; i < free.size(); ++i) theta[static_cast<std::size_t>(i)] = truth.params[free.id(i)];
  EquilibriumResult eq;
  solve_equilibrium(truth.params, truth.options, samples[5].load_N, samples[5].slip, 0.0, {}, &eq);
  double h = eq.output.sinkage_m;
  const double* blocks[2] = {theta.data(), &h};
  std::array<double, kSampleResiduals * kMaxFreeParams> jt{};
  std::array<double, kSampleResiduals> jh{}, res{};
  double* jac[2] = {jt.data(), jh.data()};
  const bool with_jacobian = state.range(1) != 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(cost->Evaluate(blocks, res.data(), with_jacobian ? jac : nullptr));
  }
  state.SetLabel(c.name + (with_jacobian ? " residual+jacobian" : " residual"));
}
BENCHMARK(BM_SampleCost)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

/// The node's default grid around wheel A's load of 64.68 N.
FeedForwardGrid feed_forward_grid() {
  FeedForwardGrid g;
  g.load_min_N = 0.5 * 64.68;
  g.load_max_N = 1.5 * 64.68;
  return g;
}

// What the estimation thread spends after each estimate: the whole table
// (9 maximum-drawbar searches, 9 x 23 torques with sigmas).
void BM_FeedForwardTableBuild(benchmark::State& state) {
  const test::Fjs1Estimate f;
  auto table = std::make_unique<FeedForwardTable>();
  for (auto _ : state) benchmark::DoNotOptimize(table->build(f.view, feed_forward_grid()));
}
BENCHMARK(BM_FeedForwardTableBuild)->Unit(benchmark::kMillisecond);

// What the fast path spends per wheel and sample: one interpolation.
void BM_FeedForwardLookup(benchmark::State& state) {
  const test::Fjs1Estimate f;
  auto table = std::make_unique<FeedForwardTable>();
  table->build(f.view, feed_forward_grid());
  double load = 40.0;
  for (auto _ : state) {
    load = load > 90.0 ? 40.0 : load + 0.37;
    benchmark::DoNotOptimize(table->at(load, 0.2));
  }
}
BENCHMARK(BM_FeedForwardLookup)->Unit(benchmark::kNanosecond);

bool inside(const test::AccuracyCase& c, const ModelConfig& truth, double cohesion, double phi, double k) {
  return std::abs(phi - truth.params[Param::kFrictionAngle]) / kDegToRad <= test::kPhiBound_deg &&
         std::abs(k / truth.params[c.shear_param] - 1.0) <= test::kShearModulusBoundRel &&
         test::cohesion_within(cohesion, truth.params[Param::kCohesion]);
}

/// First sample after which the online estimate stays inside the bounds;
/// `trusted_at` is the first sample at which all quality flags were set.
int online_convergence_sample(const test::AccuracyCase& c, const ModelConfig& truth, int* changes, int* trusted_at) {
  const std::vector<FitSample> stream =
      test::shuffled_stream(truth, test::accuracy_spec(c, 1), 6, 0.0, kSampleInterval_s);
  OnlineEstimator est;
  const ModelConfig start = test::generic_start(truth, c.shear_param);
  const FreeParameters free = FreeParameters::parse(c.free);
  est.init(start, free, weak_prior(free, start.params), NoiseConfig{}, test::iteration_bounded_settings());
  int since = -1;
  *trusted_at = -1;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    est.push(stream[i]);
    if (!est.solve_due()) continue;
    est.update();
    const OnlineEstimate& e = est.estimate();
    const bool ok = e.valid && inside(c, truth, e.value_si[0], e.value_si[1], e.value_si[2]);
    if (e.trusted() && *trusted_at < 0) *trusted_at = static_cast<int>(i) + 1;
    if (std::getenv("WTIM_TRACE") != nullptr) {
      std::fprintf(stderr, "%zu c=%.0f phi=%.2f K=%.4f v%d c%d e%d r%d chi2=%.2f it=%d ch=%d D=%.2f\n", i + 1,
                   e.value_si[0], e.value_si[1] / kDegToRad, e.value_si[2], e.valid, e.converged,
                   e.excitation_sufficient, e.residual_consistent, e.chi2_per_dof, e.iterations,
                   static_cast<int>(est.changes_detected()), est.change_statistic());
    }
    if (ok && since < 0) since = static_cast<int>(i) + 1;
    if (!ok) since = -1;
  }
  *changes = static_cast<int>(est.changes_detected());
  return since;
}

void print_accuracy_table() {
  std::cout << "| soil | free | noise sigma (DP, T) | true c [Pa] / phi [deg] / K [mm] | WTIM fit c / phi / K "
               "(+- 1 sigma) | identifiable | Iagnemma 2004 c / phi | online: in bounds from sample (s at 10 Hz) | "
               "online: all flags first set | online: changes detected |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const test::AccuracyCase& c : test::accuracy_cases()) {
    const ModelConfig truth = test::paper_config(c.file);
    const test::SyntheticRun run = test::synthetic_run(truth, test::accuracy_spec(c, 1));
    const FitInput in = fit_input(c, truth, run.samples);
    const FitResult r = fit_batch(in);
    const BaselineResult b = linearized_baseline(in.model.params, in.model.options, in.samples);
    const auto sd = [&](Param p) { return r.posterior.std_si[r.free.index_of(p)]; };
    bool all_ident = r.posterior.all_identifiable();
    int changes = 0, trusted_at = -1;
    const int conv = online_convergence_sample(c, truth, &changes, &trusted_at);
    std::printf(
        "| %s | %s | %.3g N, %.3g N m | %.0f / %.1f / %.1f | %.0f +- %.0f / %.2f +- %.2f / %.2f +- %.2f %s | %s "
        "| %s | %s | %d | %d |\n",
        c.name.c_str(), c.free.c_str(), run.drawbar_sigma_N, run.torque_sigma_Nm, truth.params[Param::kCohesion],
        truth.params[Param::kFrictionAngle] / kDegToRad, truth.params[c.shear_param] * 1e3, r.params[Param::kCohesion],
        sd(Param::kCohesion), r.params[Param::kFrictionAngle] / kDegToRad, sd(Param::kFrictionAngle) / kDegToRad,
        r.params[c.shear_param] * 1e3, sd(c.shear_param) * 1e3,
        inside(c, truth, r.params[Param::kCohesion], r.params[Param::kFrictionAngle], r.params[c.shear_param])
            ? "(in bounds)"
            : "(OUT of bounds)",
        all_ident ? "yes" : "no",
        b.ok ? (std::to_string(static_cast<int>(b.cohesion_Pa)) + " / " +
                std::to_string(b.friction_angle_rad / kDegToRad).substr(0, 5))
                   .c_str()
             : b.error,
        conv < 0
            ? "not within 288 samples"
            : (std::to_string(conv) + " (" + std::to_string(conv * kSampleInterval_s).substr(0, 4) + " s)").c_str(),
        trusted_at, changes);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--accuracy") == 0) {
      print_accuracy_table();
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
