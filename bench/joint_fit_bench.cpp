// The joint fit over seeds (issue 15, item 3): the paper's wheels A and B
// on one FJS-1 soil (3 loads x 16 slips each, 5 % drawbar and 2 % torque
// noise, stated), fitted with the soil shared.  Per scenario it prints:
// - how often the agreement test says "disagree" (p < kAgreementAlpha):
//   the false-alarm rate when both wheels ran on the same soil, the power
//   when wheel B's soil had phi raised by the scenario's offset;
// - for the same soil, how often the truth lies within 1 and 2 joint sigma
//   (goal, as the calibration table's: 57-79 % and 90-99 % at 200 seeds).
// Not a test: minutes of CPU.
//   build/bin/bench_joint_fit [--seeds A:B] [--offsets 0,0.05,0.1,0.2,1,3]
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "synthetic_data.h"
#include "wtim/estimator/joint_fit.h"

namespace {

using namespace wtim;
using namespace wtim::estimator;

constexpr std::array<Param, 3> kSoil = {Param::kCohesion, Param::kFrictionAngle, Param::kShearModulus};

test::SyntheticSpec spec(unsigned seed) {
  test::SyntheticSpec s;
  s.loads_N = {50.0, 65.0, 80.0};
  s.slips = test::slip_range(0.05, 0.8, 0.05);
  s.seed = seed;
  return s;
}

FitInput dataset(const ModelConfig& truth, const ModelConfig& start, unsigned seed) {
  FitInput in;
  in.model = start;
  in.free = FreeParameters::parse("c,phi,K");
  in.prior = weak_prior(in.free, start.params);
  in.samples = test::synthetic_run(truth, spec(seed)).samples;
  return in;
}

struct Tally {
  int runs = 0, failed = 0, disagree = 0;
  std::array<int, 3> within1{}, within2{};
};

void run(double phi_offset_deg, unsigned seed, Tally* t) {
  const ModelConfig a = test::paper_config("table4_fjs1_wheel_a.toml");
  const ModelConfig b = test::paper_config("table4_fjs1_wheel_b.toml");
  ModelConfig b_truth = b;
  b_truth.params[Param::kFrictionAngle] += phi_offset_deg * kDegToRad;
  JointFitInput in;
  in.datasets.push_back(dataset(a, a, seed));
  in.datasets.push_back(dataset(b_truth, b, seed + 100000));
  in.shared = in.datasets[0].free;
  ++t->runs;
  JointFitResult r;
  try {
    r = fit_joint(in);
  } catch (const FitError& e) {
    std::fprintf(stderr, "seed %u, offset %.0f deg: %s\n", seed, phi_offset_deg, e.what());
    r.failed = true;
  }
  if (r.failed) {
    ++t->failed;
    return;
  }
  t->disagree += r.agreement.agree() ? 0 : 1;
  for (std::size_t i = 0; i < kSoil.size(); ++i) {
    const JointParam& p = r.params[i];
    const double z = std::abs(p.value_si - a.params[kSoil[i]]) / p.std_si;
    t->within1[i] += z <= 1.0 ? 1 : 0;
    t->within2[i] += z <= 2.0 ? 1 : 0;
  }
}

double pct(int k, int n) { return n > 0 ? 100.0 * k / n : 0.0; }

}  // namespace

int main(int argc, char** argv) {
  unsigned first = 1, last = 201;
  std::vector<double> offsets = {0.0, 0.05, 0.1, 0.2, 1.0, 3.0};
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seeds") == 0 && std::sscanf(argv[i + 1], "%u:%u", &first, &last) != 2) {
      std::fprintf(stderr, "--seeds: expects A:B, got '%s'\n", argv[i + 1]);
      return 2;
    }
    if (std::strcmp(argv[i], "--offsets") == 0) {
      offsets.clear();
      std::stringstream list(argv[i + 1]);
      for (std::string item; std::getline(list, item, ',');) offsets.push_back(std::strtod(item.c_str(), nullptr));
    }
  }
  std::printf("| wheel B's phi offset | runs | failed | 'disagree' %% | c, phi, K within 1 sigma %% | within 2 sigma %% |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (double offset : offsets) {
    Tally t;
    for (unsigned seed = first; seed < last; ++seed) run(offset, seed, &t);
    const int ok = t.runs - t.failed;
    std::printf("| %.2f deg | %d | %d | %.1f | ", offset, t.runs, t.failed, pct(t.disagree, ok));
    if (offset == 0.0) {
      std::printf("%.0f, %.0f, %.0f | %.0f, %.0f, %.0f |\n", pct(t.within1[0], ok), pct(t.within1[1], ok),
                  pct(t.within1[2], ok), pct(t.within2[0], ok), pct(t.within2[1], ok), pct(t.within2[2], ok));
    } else {
      std::printf("(truth differs) | |\n");
    }
    std::fflush(stdout);
  }
  return 0;
}
