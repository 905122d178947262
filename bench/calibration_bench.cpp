// Sigma calibration (issue 16, item 3): how often the truth lies within 1 and
// 2 reported sigmas, per parameter, over seeded runs, batch and online.  Not
// a test: minutes to an hour of CPU (short versions run as `slow` tests).
//
// Cells: soil (FJS-1, sand, clay: the accuracy cases) x input noise (slip
// sigma 0, 0.01, 0.02; AR(1) rho 0 or 0.9 of the slip error; load noise 3 %),
// each stated to the estimator as the fits' input noise.
//   - batch: the accuracy case's sweep (3 loads x 16 slips, 5 % drawbar and
//     2 % torque noise) fitted from the generic start, AR(1) along the sweep;
//   - online: 60 s of sweep_drive.h through the online estimator, the last
//     estimate.
// Goal: each cell's 1 sigma coverage inside 57-79 % and 2 sigma inside
// 90-99 % at 200 seeds (its 99.9 % binomial interval), pooled 68 +- 2 % and
// 95 +- 1 %.
//   build/bin/bench_calibration --list
//   build/bin/bench_calibration --mode batch --seeds 200 [--cells A:B]
// prints one markdown row per cell as it finishes, then the pooled figures.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "accuracy_case.h"
#include "estimator_cases.h"
#include "online_stream.h"
#include "sweep_drive.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/online_estimator.h"

namespace {

using namespace wtim;
using namespace wtim::estimator;

constexpr double kOnlineRun_s = 60.0;
constexpr double kBinomialZ = 3.29;  // two-sided 99.9 %

struct Cell {
  int soil = 0;
  double slip_std = 0.0;
  double rho = 0.0;
  double load_fraction = 0.0;
};

std::vector<Cell> all_cells() {
  std::vector<Cell> cells;
  for (int soil = 0; soil < 3; ++soil) {
    for (double slip : {0.0, 0.01, 0.02}) {
      for (double rho : {0.0, 0.9}) {
        if (slip == 0.0 && rho != 0.0) continue;
        cells.push_back({soil, slip, rho, 0.0});
      }
    }
    cells.push_back({soil, 0.0, 0.0, 0.03});
  }
  return cells;
}

struct Tally {
  int runs = 0, failed = 0;
  std::array<int, 3> within1{}, within2{};
  std::array<double, 3> sum_z2{}, sum_z{};
  /// Batch only: the fits' chi2/dof, and how many were not stated_noise.
  double sum_chi2_per_dof = 0.0;
  int not_stated = 0;
  void add_z(int i, double z) {
    const auto k = static_cast<std::size_t>(i);
    within1[k] += std::abs(z) <= 1.0 ? 1 : 0;
    within2[k] += std::abs(z) <= 2.0 ? 1 : 0;
    sum_z2[k] += z * z;
    sum_z[k] += z;
  }
  void add(const Tally& o) {
    runs += o.runs;
    failed += o.failed;
    for (std::size_t k = 0; k < 3; ++k) {
      within1[k] += o.within1[k];
      within2[k] += o.within2[k];
      sum_z2[k] += o.sum_z2[k];
      sum_z[k] += o.sum_z[k];
    }
    sum_chi2_per_dof += o.sum_chi2_per_dof;
    not_stated += o.not_stated;
  }
};

/// The free parameters (c, phi, shear) against the truth, in sigmas.
void score(const test::AccuracyCase& c, const Params<double>& truth, const double* value, const double* std,
           Tally* t) {
  const std::array<Param, 3> ids = {Param::kCohesion, Param::kFrictionAngle, c.shear_param};
  for (int i = 0; i < 3; ++i) t->add_z(i, (value[i] - truth[ids[static_cast<std::size_t>(i)]]) / std[i]);
}

/// How the batch fits treat input noise and correlation (--eiv, --no-sandwich).
BatchFitSettings g_batch;
/// Whether the batch fits are told the slip error's correlation time
/// ([noise] slip_correlation_time_s; --no-stated-correlation: not).
bool g_state_correlation = true;

Tally batch_run(const Cell& cell, unsigned seed) {
  const test::AccuracyCase c = test::accuracy_cases()[static_cast<std::size_t>(cell.soil)];
  const ModelConfig truth = test::paper_config(c.file);
  test::SyntheticSpec spec = test::accuracy_spec(c, seed);
  spec.slip_noise_std = cell.slip_std;
  spec.slip_noise_rho = cell.rho;
  spec.load_noise_std_N = cell.load_fraction * test::mean_load_N(c);
  FitInput in = test::accuracy_cell_input(c, truth, spec);
  // The samples are 1 s apart, so rho per sample is exp(-1 / tau).
  if (cell.rho > 0.0 && g_state_correlation) in.noise.input.slip_correlation_time_s = -1.0 / std::log(cell.rho);
  Tally t;
  t.runs = 1;
  const FitResult r = fit_batch(in, g_batch);
  if (r.failed) {
    t.failed = 1;
    return t;
  }
  std::array<double, 3> value{}, std{};
  for (int i = 0; i < 3; ++i) {
    value[static_cast<std::size_t>(i)] = r.params[r.free.id(i)];
    std[static_cast<std::size_t>(i)] = r.posterior.std_si[i];
  }
  score(c, truth.params, value.data(), std.data(), &t);
  t.sum_chi2_per_dof = r.chi2_per_dof;
  t.not_stated = r.covariance_kind != CovarianceKind::kStatedNoise ? 1 : 0;
  return t;
}

Tally online_run(const Cell& cell, unsigned seed) {
  const test::AccuracyCase c = test::accuracy_cases()[static_cast<std::size_t>(cell.soil)];
  const ModelConfig truth = test::paper_config(c.file);
  test::DriveNoise noise;
  noise.slip_std = cell.slip_std;
  noise.rho = cell.rho;
  noise.load_std_fraction = cell.load_fraction;
  noise.state_input_sigma = true;
  test::SweepDrive d(c, noise, seed);
  d.set_truth(truth);
  const ModelConfig start = test::generic_start(truth, c.shear_param);
  const FreeParameters free = FreeParameters::parse(c.free);
  NoiseConfig stated;
  if (cell.rho > 0.0 && g_state_correlation) {
    stated.input.slip_correlation_time_s = test::SweepDrive::correlation_time_s(cell.rho);
  }
  OnlineEstimator est;
  if (!est.init(start, free, weak_prior(free, start.params), stated, test::iteration_bounded_settings())) {
    std::fprintf(stderr, "init: %s\n", est.error().c_str());
    std::exit(2);
  }
  d.drive(&est, kOnlineRun_s);
  Tally t;
  t.runs = 1;
  const OnlineEstimate& e = est.estimate();
  if (!e.valid || !e.converged) {
    if (std::getenv("WTIM_BENCH_DEBUG") != nullptr) {
      std::fprintf(stderr, "seed %u: valid %d converged %d chi2/dof %.2f n %d solves %llu fallbacks %llu it %d\n", seed,
                   e.valid, e.converged, e.chi2_per_dof, e.window_samples, static_cast<unsigned long long>(e.solves),
                   static_cast<unsigned long long>(e.tracking_fallbacks), e.iterations);
    }
    t.failed = 1;  // not a result a controller would act on
    return t;
  }
  score(c, truth.params, e.value_si.data(), e.std_si.data(), &t);
  return t;
}

/// On stderr, what the table leaves out: the mean z (a bias every seed
/// shares) and, batch, the mean chi2/dof and the fits not resting on the
/// stated noise.
void print_detail(const std::string& name, const Tally& t) {
  const int n = t.runs - t.failed;
  if (n == 0) return;
  std::fprintf(stderr, "%s: mean z %.2f, %.2f, %.2f", name.c_str(), t.sum_z[0] / n, t.sum_z[1] / n, t.sum_z[2] / n);
  if (name.rfind("batch", 0) == 0) {
    std::fprintf(stderr, "; mean chi2/dof %.3f; not stated_noise %d of %d", t.sum_chi2_per_dof / n, t.not_stated, n);
  }
  std::fprintf(stderr, "\n");
}

bool inside(int within, int n, double p) {
  if (n == 0) return false;
  const double half = kBinomialZ * std::sqrt(p * (1.0 - p) / n);
  const double f = static_cast<double>(within) / n;
  return f >= p - half && f <= p + half;
}

std::string cell_name(const std::string& mode, const Cell& cell) {
  static const char* soils[] = {"FJS-1", "sand", "clay"};
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s | %s | %.2f | %.1f | %.0f %%", mode.c_str(), soils[cell.soil], cell.slip_std,
                cell.rho, 100.0 * cell.load_fraction);
  return buf;
}

void print_row(const std::string& name, const Tally& t) {
  const int n = t.runs - t.failed;
  std::string cells;
  bool all_inside = n > 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double c1 = n > 0 ? 100.0 * t.within1[k] / n : 0.0, c2 = n > 0 ? 100.0 * t.within2[k] / n : 0.0;
    const bool ok = inside(t.within1[k], n, 0.6827) && inside(t.within2[k], n, 0.9545);
    all_inside = all_inside && ok;
    char buf[96];
    std::snprintf(buf, sizeof buf, " %.0f / %.0f (%.2f)%s |", c1, c2, n > 0 ? std::sqrt(t.sum_z2[k] / n) : 0.0,
                  ok ? "" : " ✗");
    cells += buf;
  }
  std::printf("| %s | %d | %d |%s %s |\n", name.c_str(), t.runs, t.failed, cells.c_str(), all_inside ? "yes" : "no");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int from = 0, to = -1, seeds = 200;
  std::string mode = "batch";
  const std::vector<Cell> cells = all_cells();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--list") {
      for (std::size_t k = 0; k < cells.size(); ++k) std::printf("%zu | %s\n", k, cell_name("-", cells[k]).c_str());
      return 0;
    } else if (a == "--cells" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%d:%d", &from, &to) != 2) return 64;
    } else if (a == "--seeds" && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else if (a == "--eiv") {
      g_batch.input_noise = InputNoiseMethod::kErrorsInVariables;
    } else if (a == "--no-sandwich") {
      g_batch.sandwich = false;
    } else if (a == "--no-stated-correlation") {
      g_state_correlation = false;
    } else if (a == "--mode" && i + 1 < argc) {
      mode = argv[++i];
      if (mode != "batch" && mode != "online") return 64;
    } else {
      std::fprintf(stderr, "usage: %s [--list] [--mode batch|online] [--seeds N] [--cells A:B] [--eiv] [--no-sandwich] "
                   "[--no-stated-correlation]\n",
                   argv[0]);
      return 64;
    }
  }
  if (to < 0 || to > static_cast<int>(cells.size())) to = static_cast<int>(cells.size());
  std::printf("| mode | soil | slip sigma | rho | load sigma | runs | failed | c: 1σ / 2σ %% (RMS z) | φ | K or K_w | "
              "inside 99.9 %% |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  Tally total;
  for (int k = from; k < to; ++k) {
    const Cell& cell = cells[static_cast<std::size_t>(k)];
    Tally t;
    for (int s = 0; s < seeds; ++s) {
      const unsigned seed = 7000u + static_cast<unsigned>(k * 1000 + s);
      t.add(mode == "batch" ? batch_run(cell, seed) : online_run(cell, seed));
    }
    print_row(cell_name(mode, cell), t);
    print_detail(cell_name(mode, cell), t);
    total.add(t);
  }
  // Pooled: 68 +- 2 % and 95 +- 1 % is the goal.
  const int n = total.runs - total.failed;
  std::printf("| **pooled %s, cells %d:%d** | | | | | %d | %d |", mode.c_str(), from, to, total.runs, total.failed);
  for (std::size_t k = 0; k < 3; ++k) {
    std::printf(" %.1f / %.1f (%.2f) |", n > 0 ? 100.0 * total.within1[k] / n : 0.0,
                n > 0 ? 100.0 * total.within2[k] / n : 0.0, n > 0 ? std::sqrt(total.sum_z2[k] / n) : 0.0);
  }
  std::printf(" |\n");
  return 0;
}
