// Class-confidence and feed-forward calibration (issue 16, item 6): when the
// classifier says "class X with confidence p", X should be right with a
// frequency near p; and the true slip of maximum drawbar pull should lie
// within the reported one's 1 sigma in 68 % of runs (goal 68 +- 7 %).
// Not a test: a minute of CPU.
//
// Each run draws a truth soil from one class of data/soils.toml as the
// classifier models it (each of c, phi, K from the class's mean and spread,
// Gaussian, the rest of the soil the class's or FJS-1's), sweeps FJS-1's
// wheel A over it (the accuracy case: 3 loads x 16 slips, 5 % drawbar and
// 2 % torque noise), fits c, phi, K and classifies the estimate with its
// covariance, and computes the feed-forward's maximum drawbar pull at the
// middle load against the truth's (find_max_drawbar), where neither lies at
// the edge of the slip range.  Only classes that give c, phi and K take part.
//   build/bin/bench_class_calibration [--seeds N]
// prints, per confidence bin, how often the class was right, and the runs
// answered "unknown".
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "accuracy_case.h"
#include "wtim/estimator/batch_fit.h"
#include "wtim/estimator/classifier.h"
#include "wtim/estimator/feed_forward.h"
#include "wtim/max_drawbar.h"
#include "wtim/estimator/soil_library.h"

namespace {

using namespace wtim;
using namespace wtim::estimator;

constexpr int kBins = 5;  // confidence [0.5, 0.6), ..., [0.9, 1.0]

bool gives_c_phi_k(const SoilClass& c) {
  return c.find(Param::kCohesion) != nullptr && c.find(Param::kFrictionAngle) != nullptr &&
         c.find(Param::kShearModulus) != nullptr;
}

struct Tally {
  std::array<int, kBins> n{}, right{};
  std::array<double, kBins> confidence_sum{};
  int low = 0, low_right = 0;  ///< confidence below 0.5
  int unknown = 0, failed = 0, runs = 0;
  int ff = 0, ff_slip_within = 0, ff_drawbar_within = 0, ff_edge = 0;
};

constexpr double kSlipFrom = 0.02, kSlipTo = 0.9;

/// The feed-forward's maximum drawbar pull against the truth's, in sigmas.
void score_feed_forward(const ModelConfig& truth, const FitResult& r, const FreeParameters& free, double load_N,
                        Tally* t) {
  const FitModel model{r.params, truth.options, free, {}};
  std::array<double, kMaxFreeParams> theta{};
  for (int i = 0; i < free.size(); ++i) theta[static_cast<std::size_t>(i)] = r.params[free.id(i)];
  EstimateView e{&model, theta.data(), r.posterior.covariance_si, {r.slip_min, r.slip_max, r.load_min_N, r.load_max_N}};
  MaxDrawbar est;
  DrawbarPeak real;
  if (!max_drawbar(e, load_N, kSlipFrom, kSlipTo, 0.0, &est).ok() ||
      !find_max_drawbar(truth.params, truth.options, load_N, kSlipFrom, kSlipTo, 0.0, {}, &real).ok()) {
    return;
  }
  if (est.at_range_edge || real.at_range_edge || !(est.slip.sigma > 0.0)) {
    ++t->ff_edge;
    return;
  }
  ++t->ff;
  t->ff_slip_within += std::abs(est.slip.value - real.slip) <= est.slip.sigma ? 1 : 0;
  t->ff_drawbar_within += std::abs(est.drawbar_N.value - real.drawbar_N) <= est.drawbar_N.sigma ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 50;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seeds" && i + 1 < argc) {
      seeds = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--seeds N]\n", argv[0]);
      return 64;
    }
  }
  const SoilLibrary library = SoilLibrary::load(std::string(WTIM_SOURCE_DIR) + "/data/soils.toml");
  const ModelConfig base = test::paper_config("table4_fjs1_wheel_a.toml");
  const test::AccuracyCase fjs1 = test::accuracy_cases()[0];
  const FreeParameters free = FreeParameters::parse("c,phi,K");
  Tally t;
  std::mt19937_64 rng(20261223);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (const SoilClass& cls : library.classes()) {
    if (!gives_c_phi_k(cls)) continue;
    for (int s = 0; s < seeds; ++s) {
      ModelConfig truth = base;
      for (const SoilValue& v : cls.values) truth.params[v.id] = v.value_si;
      for (Param p : {Param::kCohesion, Param::kFrictionAngle, Param::kShearModulus}) {
        const SoilValue* v = cls.find(p);
        const Bounds b = physical_bounds(p);
        truth.params[p] = std::clamp(v->value_si + v->std_si * gauss(rng), b.lower, b.upper);
      }
      FitInput in;
      in.model = test::generic_start(truth, Param::kShearModulus);
      in.free = free;
      in.prior = weak_prior(free, in.model.params);
      in.samples = test::synthetic_run(truth, test::accuracy_spec(fjs1, 100u + static_cast<unsigned>(s))).samples;
      ++t.runs;
      if (in.samples.size() < 10) {
        ++t.failed;
        continue;
      }
      FitResult r;
      try {
        r = fit_batch(in);
      } catch (const FitError&) {
        ++t.failed;
        continue;
      }
      if (r.failed) {
        ++t.failed;
        continue;
      }
      score_feed_forward(truth, r, free, fjs1.loads_N[1], &t);
      Eigen::VectorXd x(free.size());
      for (int i = 0; i < free.size(); ++i) x[i] = r.params[free.id(i)];
      const Classification c = classify(library, free, x, r.posterior.covariance_si, &r.prior);
      if (c.id == kUnknownSoil) {
        ++t.unknown;
        continue;
      }
      const bool right = c.id == cls.id;
      if (c.confidence < 0.5) {
        ++t.low;
        t.low_right += right ? 1 : 0;
        continue;
      }
      const int bin = std::min(kBins - 1, static_cast<int>((c.confidence - 0.5) / 0.1));
      ++t.n[static_cast<std::size_t>(bin)];
      t.right[static_cast<std::size_t>(bin)] += right ? 1 : 0;
      t.confidence_sum[static_cast<std::size_t>(bin)] += c.confidence;
    }
  }
  std::printf("| confidence | runs | mean confidence | right | goal (bin centre +- 0.05) |\n|---|---|---|---|---|\n");
  if (t.low > 0) std::printf("| < 0.5 | %d | | %.2f | |\n", t.low, static_cast<double>(t.low_right) / t.low);
  for (int b = 0; b < kBins; ++b) {
    const int n = t.n[static_cast<std::size_t>(b)];
    const double centre = 0.55 + 0.1 * b;
    if (n == 0) {
      std::printf("| %.1f-%.1f | 0 | - | - | %.2f |\n", 0.5 + 0.1 * b, 0.6 + 0.1 * b, centre);
      continue;
    }
    std::printf("| %.1f-%.1f | %d | %.3f | %.2f | %.2f |\n", 0.5 + 0.1 * b, 0.6 + 0.1 * b, n,
                t.confidence_sum[static_cast<std::size_t>(b)] / n,
                static_cast<double>(t.right[static_cast<std::size_t>(b)]) / n, centre);
  }
  std::printf("\n%d runs: %d unknown, %d failed or unfittable\n", t.runs, t.unknown, t.failed);
  std::printf("feed-forward at %.2f N, %d runs (%d with a maximum at the range's edge left out): the true slip of "
              "maximum drawbar pull within 1 sigma in %.1f %% (goal 68 +- 7 %%), the maximum itself in %.1f %%\n",
              fjs1.loads_N[1], t.ff, t.ff_edge, t.ff > 0 ? 100.0 * t.ff_slip_within / t.ff : 0.0,
              t.ff > 0 ? 100.0 * t.ff_drawbar_within / t.ff : 0.0);
  return 0;
}
