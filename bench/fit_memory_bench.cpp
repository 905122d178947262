// The batch fit's heap per row (issue 14, item 10), measured, not asserted:
//   build/bin/bench_fit_memory [--rows 1000,10000,100000]
// For each size, a synthetic FJS-1 run (wheel A, loads 40-80 N, slips
// -0.5..0.7, seeded noise) is fitted for c, phi, K.  The heap in use is read
// from glibc's mallinfo2() before the fit and after every solver iteration
// (the fit's progress hook, unthrottled), when the solver's problem is alive;
// bytes per row = (peak - before) / rows.  Goal: <= 1 kB per row at 10^5.
#include <malloc.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "paper_cases.h"
#include "synthetic_data.h"
#include "wtim/estimator/batch_fit.h"

namespace {

using namespace wtim;
using namespace wtim::estimator;

std::size_t heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;  // small-block heap in use plus mmapped blocks
}

std::vector<FitSample> run_of(const ModelConfig& truth, int rows) {
  // loads x slips = rows, both axes as even as the count allows
  const int loads = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(rows) / 100.0)));
  test::SyntheticSpec spec;
  for (int i = 0; i < loads; ++i) spec.loads_N.push_back(40.0 + 40.0 * i / std::max(1, loads - 1));
  const int slips = (rows + loads - 1) / loads;
  for (int i = 0; i < slips; ++i) spec.slips.push_back(-0.5 + 1.2 * i / std::max(1, slips - 1));
  spec.seed = 3;
  std::vector<FitSample> s = test::synthetic_run(truth, spec).samples;
  if (static_cast<int>(s.size()) > rows) s.resize(static_cast<std::size_t>(rows));
  return s;
}

void measure(int rows) {
  const ModelConfig truth = test::paper_config("table4_fjs1_wheel_a.toml");
  FitInput in;
  in.model = truth;
  in.model.params[Param::kCohesion] = 400.0;  // the generic start of the node
  in.model.params[Param::kFrictionAngle] = 30.0 * kDegToRad;
  in.model.params[Param::kShearModulus] = 0.01;
  in.free = FreeParameters::parse("c,phi,K");
  in.prior = weak_prior(in.free, in.model.params);
  in.samples = run_of(truth, rows);
  const std::size_t n = in.samples.size();
  BatchFitSettings settings;
  settings.max_rows = static_cast<int>(n);
  settings.progress_period_s = 0.0;
  const std::size_t before = heap_in_use();
  std::size_t peak = before;
  settings.progress = [&peak](const std::string&) { peak = std::max(peak, heap_in_use()); };
  const FitResult r = fit_batch(std::move(in), settings);
  const double per_row = static_cast<double>(peak - before) / static_cast<double>(n);
  std::printf("| %zu | %.1f | %.0f | %s |\n", n, static_cast<double>(peak - before) / 1e6, per_row,
              r.failed ? "failed" : "ok");
}

}  // namespace

int main(int argc, char** argv) {
  std::string list = "1000,10000,100000";
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--rows") list = argv[i + 1];
  }
  std::printf("| rows | fit heap peak [MB] | bytes per row | fit |\n|---|---|---|---|\n");
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) measure(std::atoi(item.c_str()));
  return 0;
}
