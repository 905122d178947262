// The change detector's false-alarm rate and detection delay (issue 16,
// item 4), measured in simulated time, deterministically, through the real
// online estimator.  Not a test: hours of CPU.  Each cell is a soil x slip
// noise x AR(1) rho x stated-sigma factor x glitch rate:
//   - false alarms: `--hours H` of driving on one soil per cell (the first
//     60 s of each step run, acquisition from a generic start, are counted
//     apart);
//   - detection: `--steps N` runs per cell of 60 s on the soil, then a step of
//     phi by 1.5 deg, c by its accuracy bound or K by 15 %, with the delay to
//     the first alarm (goal: >= 95 % within 10 s);
//   - over both, estimates flagged converged outside the bounds of every soil
//     of the run (goal: none), and of those the ones also flagged
//     identifiable (their sigma within the accuracy targets).
//   build/bin/bench_change_detection --list                 the cells
//   build/bin/bench_change_detection --cells 0:36 --hours 2 --steps 20 [--state-input-noise]
// prints one markdown row per cell as it finishes, then the totals of its
// cells; cells split across processes (--cells A:B) add up.
//
// The drive is tests/estimator/sweep_drive.h: two wheels at 10 Hz, a slip
// triangle 0.05 -> 0.6 -> 0.05 every 20 s, 5 % drawbar and 2 % torque noise,
// the cell's slip error, stated-sigma factor and glitches.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "accuracy_case.h"
#include "online_stream.h"
#include "sweep_drive.h"
#include "wtim/estimator/online_estimator.h"
#include "wtim/estimator/prior.h"

namespace {

using namespace wtim;
using namespace wtim::estimator;

constexpr double kWarmup_s = 60.0, kAfterStep_s = 20.0, kDetectWithin_s = 10.0;

struct Cell {
  int soil = 0;  ///< index into accuracy_cases()
  double slip_noise = 0.0;
  double rho = 0.0;
  double sigma_factor = 1.0;  ///< stated / true
  double glitch_rate = 0.0;
};

std::vector<Cell> all_cells() {
  std::vector<Cell> cells;
  for (int soil = 0; soil < 3; ++soil)
    for (double slip_noise : {0.0, 0.01, 0.02})
      for (double rho : {0.0, 0.9})
        for (double factor : {0.5, 2.0})
          for (double glitch : {0.0, 0.005}) {
            if (slip_noise == 0.0 && rho != 0.0) continue;  // no error to correlate
            cells.push_back({soil, slip_noise, rho, factor, glitch});
          }
  return cells;
}

/// --state-input-noise: the samples state their slip sigma, and the
/// estimator the slip error's correlation time (issue 16, item 1).  Off, the
/// input noise is not stated, as when the first figures were measured.
bool g_state_input_noise = false;

/// The drive of one cell (sweep_drive.h).
test::SweepDrive make_drive(const test::AccuracyCase& c, const Cell& cell, unsigned seed) {
  test::DriveNoise noise;
  noise.slip_std = cell.slip_noise;
  noise.rho = cell.rho;
  noise.sigma_factor = cell.sigma_factor;
  noise.glitch_rate = cell.glitch_rate;
  noise.state_input_sigma = g_state_input_noise;
  return test::SweepDrive(c, noise, seed);
}

/// The estimator's noise config: the correlation time of the cell's slip
/// error when stated.
NoiseConfig stated_noise(const Cell& cell) {
  NoiseConfig n;
  if (g_state_input_noise && cell.rho > 0.0) {
    n.input.slip_correlation_time_s = test::SweepDrive::correlation_time_s(cell.rho);
  }
  return n;
}

struct Estimator {
  OnlineEstimator est;
  Estimator(const test::AccuracyCase& c, const ModelConfig& truth, const Cell& cell) {
    const ModelConfig start = test::generic_start(truth, c.shear_param);
    const FreeParameters free = FreeParameters::parse(c.free);
    if (!est.init(start, free, weak_prior(free, start.params), stated_noise(cell), test::iteration_bounded_settings())) {
      std::fprintf(stderr, "init: %s\n", est.error().c_str());
      std::exit(2);
    }
  }
};

bool inside(const test::AccuracyCase& c, const Params<double>& truth, const OnlineEstimate& e) {
  return std::abs(e.value_si[1] - truth[Param::kFrictionAngle]) / kDegToRad <= test::kPhiBound_deg &&
         std::abs(e.value_si[2] / truth[c.shear_param] - 1.0) <= test::kShearModulusBoundRel &&
         test::cohesion_within(e.value_si[0], truth[Param::kCohesion]);
}

struct Tally {
  double hours = 0.0;
  long false_alarms = 0;
  long score_false_alarms = 0;  ///< of which the score test raised (change_detector.h)
  long steps = 0, detected = 0, detected_in_time = 0;
  /// By the step's kind (phi, c, K): runs and those found within 10 s.
  std::array<long, 3> kind_steps{}, kind_in_time{};
  double delay_sum_s = 0.0;
  long converged = 0, converged_outside = 0;
  long identifiable_outside = 0;  ///< of those, flagged identifiable (excitation_sufficient) too
  long tested = 0, exceeded = 0;  ///< on the unchanged soil: their ratio should be about p0
  long acquisition_alarms = 0;    ///< in the first 60 s of a step run, from the generic start
  void add(const Tally& o) {
    acquisition_alarms += o.acquisition_alarms;
    tested += o.tested;
    exceeded += o.exceeded;
    hours += o.hours;
    false_alarms += o.false_alarms;
    score_false_alarms += o.score_false_alarms;
    steps += o.steps;
    detected += o.detected;
    detected_in_time += o.detected_in_time;
    for (std::size_t k = 0; k < kind_steps.size(); ++k) {
      kind_steps[k] += o.kind_steps[k];
      kind_in_time[k] += o.kind_in_time[k];
    }
    delay_sum_s += o.delay_sum_s;
    converged += o.converged;
    converged_outside += o.converged_outside;
    identifiable_outside += o.identifiable_outside;
  }
};

/// Feeds one sample, updates when due; counts converged estimates outside
/// the bounds of both `a` and `b`.
void step_once(Estimator* e, test::SweepDrive* d, const test::AccuracyCase& c, const Params<double>& a, const Params<double>& b,
               Tally* t) {
  FitSample s;
  if (!d->next(&s)) return;
  e->est.push(s);
  if (!e->est.solve_due()) return;
  e->est.update();
  const OnlineEstimate& x = e->est.estimate();
  if (!x.converged) return;
  ++t->converged;
  if (inside(c, a, x) || inside(c, b, x)) return;
  ++t->converged_outside;
  t->identifiable_outside += x.excitation_sufficient;
}

Tally false_alarm_run(const Cell& cell, double hours, unsigned seed) {
  const test::AccuracyCase c = test::accuracy_cases()[static_cast<std::size_t>(cell.soil)];
  const ModelConfig truth = test::paper_config(c.file);
  test::SweepDrive d = make_drive(c, cell, seed);
  d.set_truth(truth);
  Estimator e(c, truth, cell);
  Tally t;
  const long n = static_cast<long>(hours * 3600.0 / test::SweepDrive::kDt_s);
  for (long i = 0; i < n; ++i) step_once(&e, &d, c, truth.params, truth.params, &t);
  t.hours = hours;
  t.false_alarms = static_cast<long>(e.est.changes_detected());
  t.score_false_alarms = static_cast<long>(e.est.change_detector().score_alarms());
  t.tested = static_cast<long>(e.est.change_detector().tested());
  t.exceeded = static_cast<long>(e.est.change_detector().exceedances());
  return t;
}

Tally step_run(const Cell& cell, int kind, unsigned seed) {
  const test::AccuracyCase c = test::accuracy_cases()[static_cast<std::size_t>(cell.soil)];
  const ModelConfig a = test::paper_config(c.file);
  const ModelConfig b = test::stepped_at_accuracy_bound(c, a, kind);
  test::SweepDrive d = make_drive(c, cell, seed);
  d.set_truth(a);
  Estimator e(c, a, cell);
  Tally t;
  while (d.time_s() < kWarmup_s) step_once(&e, &d, c, a.params, a.params, &t);
  const std::uint64_t before = e.est.changes_detected();
  t.acquisition_alarms = static_cast<long>(before);
  d.set_truth(b);
  const double switch_s = d.time_s();
  double found_s = -1.0;
  while (d.time_s() < switch_s + kAfterStep_s) {
    step_once(&e, &d, c, a.params, b.params, &t);
    if (found_s < 0.0 && e.est.changes_detected() > before) found_s = d.time_s() - switch_s;
  }
  t.steps = 1;
  t.detected = found_s >= 0.0 ? 1 : 0;
  t.detected_in_time = found_s >= 0.0 && found_s <= kDetectWithin_s ? 1 : 0;
  t.kind_steps[static_cast<std::size_t>(kind)] = 1;
  t.kind_in_time[static_cast<std::size_t>(kind)] = t.detected_in_time;
  t.delay_sum_s = std::max(found_s, 0.0);
  return t;
}

std::string cell_name(const Cell& cell) {
  static const char* soils[] = {"FJS-1", "sand", "clay"};
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s | %.2f | %.1f | x%.1f | %.1f %%", soils[cell.soil], cell.slip_noise, cell.rho,
                cell.sigma_factor, 100.0 * cell.glitch_rate);
  return buf;
}

void print_row(const std::string& name, const Tally& t) {
  std::printf("| %s | %.1f | %ld (%ld) | %.3f | %ld / %ld | %ld / %ld | %.1f | %ld / %ld (%ld identifiable) "
              "| %ld/%ld, %ld/%ld, %ld/%ld |\n",
              name.c_str(), t.hours, t.false_alarms, t.score_false_alarms,
              t.tested > 0 ? static_cast<double>(t.exceeded) / t.tested : 0.0, t.acquisition_alarms, t.steps,
              t.detected_in_time, t.steps, t.detected > 0 ? t.delay_sum_s / t.detected : 0.0, t.converged_outside,
              t.converged, t.identifiable_outside, t.kind_in_time[0], t.kind_steps[0], t.kind_in_time[1],
              t.kind_steps[1], t.kind_in_time[2], t.kind_steps[2]);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int from = 0, to = -1, steps = 20;
  double hours = 2.0;
  const std::vector<Cell> cells = all_cells();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--list") {
      for (std::size_t k = 0; k < cells.size(); ++k) std::printf("%zu | %s\n", k, cell_name(cells[k]).c_str());
      return 0;
    } else if (a == "--cells" && i + 1 < argc) {
      if (std::sscanf(argv[++i], "%d:%d", &from, &to) != 2) return 64;
    } else if (a == "--hours" && i + 1 < argc) {
      hours = std::atof(argv[++i]);
    } else if (a == "--steps" && i + 1 < argc) {
      steps = std::atoi(argv[++i]);
    } else if (a == "--state-input-noise") {
      g_state_input_noise = true;
    } else {
      std::fprintf(stderr, "usage: %s [--list] [--cells A:B] [--hours H] [--steps N] [--state-input-noise]\n", argv[0]);
      return 64;
    }
  }
  if (to < 0 || to > static_cast<int>(cells.size())) to = static_cast<int>(cells.size());
  std::printf("| soil | slip noise | rho | stated sigma | glitches | hours driven | false alarms (by the score test) | exceedance share "
              "(p0 0.1) | runs with an alarm in the first 60 s | steps detected in 10 s | mean delay [s] | converged "
              "outside bounds | found in 10 s by kind (phi, c, K) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  Tally total;
  for (int k = from; k < to; ++k) {
    const Cell& cell = cells[static_cast<std::size_t>(k)];
    Tally t = false_alarm_run(cell, hours, 1000u + static_cast<unsigned>(k));
    for (int r = 0; r < steps; ++r) t.add(step_run(cell, r % 3, 5000u + static_cast<unsigned>(k * 1000 + r)));
    print_row(cell_name(cell), t);
    total.add(t);
  }
  print_row("**cells " + std::to_string(from) + ":" + std::to_string(to) + "** | | | |", total);
  return 0;
}
