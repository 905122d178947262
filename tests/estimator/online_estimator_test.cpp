// The online estimator: convergence within the issue's bounds under an
// iteration budget, leaving a poor first solve at once, gating with counted
// reasons, change detection that re-converges on the new soil, reset, and
// determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "online_stream.h"
#include "wtim/estimator/window_solver.h"

namespace wtim::estimator {
namespace {

using test::paper_config;

test::SyntheticSpec drive_spec() {
  test::SyntheticSpec s;
  s.loads_N = {50.0, 65.0, 80.0};
  s.slips = test::slip_range(0.05, 0.8, 0.05);
  return s;
}

OnlineEstimator make_estimator(const ModelConfig& start, const OnlineSettings& settings) {
  OnlineEstimator est;
  const FreeParameters free = FreeParameters::parse("c,phi,K");
  EXPECT_TRUE(est.init(start, free, weak_prior(free, start.params), NoiseConfig{}, settings)) << est.error();
  return est;
}

void drive(OnlineEstimator* est, const std::vector<FitSample>& stream) {
  for (const FitSample& s : stream) {
    est->push(s);
    if (est->solve_due()) est->update();
  }
}

bool within_bounds(const OnlineEstimate& e, double c_Pa, double phi_deg, double k_m) {
  return std::abs(e.value_si[1] / kDegToRad - phi_deg) <= test::kPhiBound_deg &&
         std::abs(e.value_si[2] - k_m) <= test::kShearModulusBoundRel * k_m &&
         test::cohesion_within(e.value_si[0], c_Pa);
}

/// A second soil for the same wheel: looser, lower friction.
ModelConfig loose_sand() {
  ModelConfig c = paper_config("table4_fjs1_wheel_a.toml");
  c.params[Param::kCohesion] = 200.0;
  c.params[Param::kFrictionAngle] = 29.0 * kDegToRad;
  c.params[Param::kShearModulus] = 0.012;
  return c;
}

TEST(OnlineEstimator, ConvergesInsideTheIssueBoundsUnderAnIterationBudget) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const OnlineSettings settings = test::iteration_bounded_settings();
  OnlineEstimator est = make_estimator(test::fjs1_start(), settings);
  drive(&est, test::shuffled_stream(truth, drive_spec(), 5, 0.0, 0.1));  // 240 samples
  const OnlineEstimate& e = est.estimate();
  EXPECT_TRUE(e.valid);
  EXPECT_LE(e.iterations, settings.budget.max_iterations);
  EXPECT_EQ(e.window_samples, settings.window_capacity);
  EXPECT_TRUE(e.converged);
  EXPECT_TRUE(e.excitation_sufficient);
  EXPECT_TRUE(e.residual_consistent) << e.chi2_per_dof;
  EXPECT_TRUE(within_bounds(e, 800.0, 37.2, 0.020))
      << e.value_si[0] << " " << e.value_si[1] / kDegToRad << " " << e.value_si[2];
  EXPECT_EQ(est.changes_detected(), 0u);
}

// One tracking iteration per update (the default budget) must not cost
// accuracy: the online estimate is where a converged solve of the same
// window would be, to a small fraction of its sigma.
TEST(OnlineEstimator, TracksTheConvergedOptimumOfItsWindow) {
  constexpr double kTrackingSigmas = 0.2;
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const OnlineSettings settings = test::iteration_bounded_settings();
  ASSERT_EQ(settings.budget.max_iterations, OnlineSettings{}.budget.max_iterations);
  const ModelConfig start = test::fjs1_start();
  OnlineEstimator est = make_estimator(start, settings);
  const std::vector<FitSample> stream = test::shuffled_stream(truth, drive_spec(), 5, 0.0, 0.1);
  drive(&est, stream);
  const OnlineEstimate& e = est.estimate();
  ASSERT_TRUE(e.trusted());
  ASSERT_EQ(est.window_size(), settings.window_capacity);
  // The window: the last `window` samples of the drive (none gated out).
  std::vector<FitSample> window(stream.end() - settings.window_capacity, stream.end());
  std::array<double, kMaxFreeParams> theta = e.value_si;
  std::vector<double> sinkage(window.size(), 0.0);
  const int n = static_cast<int>(window.size());
  initialise_sinkages(est.model(), theta.data(), window.data(), n, sinkage.data());
  const SolveOutcome o = solve_window(est.model(), weak_prior(est.free(), start.params), SolverBudget{100, 1e6, 1e-12},
                                      window.data(), n, theta.data(), sinkage.data());
  ASSERT_TRUE(o.converged) << o.message;
  for (int i = 0; i < est.free().size(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_LE(std::abs(e.value_si[k] - theta[k]), kTrackingSigmas * e.std_si[k])
        << est.free().path(i) << ": online " << e.value_si[k] << ", converged " << theta[k] << ", sigma "
        << e.std_si[k];
  }
}

/// Times of the samples at which `est` solved, driving `stream`.
std::vector<double> solve_times(OnlineEstimator* est, const std::vector<FitSample>& stream) {
  std::vector<double> t;
  for (const FitSample& s : stream) {
    est->push(s);
    if (est->solve_due() && est->update()) t.push_back(s.time_s);
  }
  return t;
}

TEST(OnlineEstimator, SolvesBySampleTimeWithSolvePeriod) {
  constexpr double kPeriod_s = 1.0;
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  OnlineSettings settings = test::iteration_bounded_settings();
  settings.solve_every_samples = 100000;  // never by count: only the sample clock
  settings.solve_period_s = kPeriod_s;
  std::vector<FitSample> stream = test::shuffled_stream(truth, drive_spec(), 2, 0.0, 0.1);
  double t = 0.0;
  for (std::size_t i = 0; i < stream.size(); ++i) {  // irregular spacing: 0.05 s, 0.35 s, 0.05 s, ...
    stream[i].time_s = t;
    t += i % 2 == 0 ? 0.05 : 0.35;
  }
  OnlineEstimator est = make_estimator(test::fjs1_start(), settings);
  const std::vector<double> times = solve_times(&est, stream);
  ASSERT_GE(times.size(), 3u);
  EXPECT_EQ(times.front(), stream[static_cast<std::size_t>(settings.min_samples - 1)].time_s);  // first when due
  for (std::size_t i = 1; i < times.size(); ++i) {
    const double gap = times[i] - times[i - 1];
    EXPECT_GE(gap, kPeriod_s - 1e-12) << "solve " << i;
    EXPECT_LT(gap, kPeriod_s + 0.35 + 1e-12) << "solve " << i;  // at the first sample past the period
  }
  // Both triggers together: whichever comes first.
  settings.solve_every_samples = 3;
  OnlineEstimator both = make_estimator(test::fjs1_start(), settings);
  const std::vector<double> both_times = solve_times(&both, stream);
  EXPECT_GT(both_times.size(), times.size());
  for (std::size_t i = 1; i < both_times.size(); ++i)
    EXPECT_LE(both_times[i] - both_times[i - 1], kPeriod_s + 0.35 + 1e-12);
}

TEST(OnlineEstimator, RejectsABadSolvePeriodNamingIt) {
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    OnlineSettings s = test::iteration_bounded_settings();
    s.solve_period_s = bad;
    OnlineEstimator est;
    const FreeParameters free = FreeParameters::parse("c,phi,K");
    const ModelConfig start = test::fjs1_start();
    EXPECT_FALSE(est.init(start, free, weak_prior(free, start.params), NoiseConfig{}, s));
    EXPECT_NE(est.error().find("online.solve_period_s"), std::string::npos) << est.error();
  }
}

TEST(OnlineEstimator, GatesImpossibleSamplesWithCountedReasons) {
  OnlineEstimator est = make_estimator(test::fjs1_start(), test::iteration_bounded_settings());
  FitSample good;
  good.slip = 0.3;
  good.load_N = 65.0;
  good.time_s = 10.0;
  good.set(static_cast<int>(Channel::kTorque), 1.0);
  EXPECT_EQ(est.push(good), PushResult::kAccepted);
  FitSample nan = good, negative = good, slip = good, blind = good, past = good, towed = good;
  nan.set(static_cast<int>(Channel::kDrawbar), std::numeric_limits<double>::quiet_NaN());
  negative.load_N = -65.0;
  slip.slip = 1.5;
  blind.present = 0;
  past.time_s = 5.0;
  towed.slip = -0.4;  // braking / towed: valid data
  towed.set(static_cast<int>(Channel::kDrawbar), -10.0);
  EXPECT_EQ(est.push(nan), PushResult::kRejected);
  EXPECT_EQ(est.push(negative), PushResult::kRejected);
  EXPECT_EQ(est.push(slip), PushResult::kRejected);
  EXPECT_EQ(est.push(blind), PushResult::kRejected);
  EXPECT_EQ(est.push(past), PushResult::kRejected);
  EXPECT_EQ(est.push(towed), PushResult::kAccepted);
  const GateCounts& g = est.gate_counts();
  EXPECT_EQ(g[static_cast<std::size_t>(GateReason::kNonFinite)], 1u);
  EXPECT_EQ(g[static_cast<std::size_t>(GateReason::kNonPositiveLoad)], 1u);
  EXPECT_EQ(g[static_cast<std::size_t>(GateReason::kSlipOutOfRange)], 1u);
  EXPECT_EQ(g[static_cast<std::size_t>(GateReason::kNoChannel)], 1u);
  EXPECT_EQ(g[static_cast<std::size_t>(GateReason::kTimeNotIncreasing)], 1u);
  EXPECT_EQ(est.window_size(), 2);
  for (double v : est.estimate().value_si) EXPECT_TRUE(std::isfinite(v));
}

TEST(OnlineEstimator, DetectsASoilChangeAndReconvergesOnTheNewSoil) {
  const ModelConfig a = paper_config("table4_fjs1_wheel_a.toml");
  const ModelConfig b = loose_sand();
  OnlineEstimator est = make_estimator(test::fjs1_start(), test::iteration_bounded_settings());
  std::vector<FitSample> stream = test::shuffled_stream(a, drive_spec(), 5, 0.0, 0.1);
  drive(&est, stream);
  ASSERT_TRUE(est.estimate().trusted());
  ASSERT_TRUE(within_bounds(est.estimate(), 800.0, 37.2, 0.020));
  const double t0 = stream.back().time_s + 0.1;
  test::SyntheticSpec spec = drive_spec();
  spec.seed = 99;
  drive(&est, test::shuffled_stream(b, spec, 5, t0, 0.1));
  EXPECT_GE(est.changes_detected(), 1u);
  const OnlineEstimate& e = est.estimate();
  EXPECT_TRUE(e.trusted());
  // On the new soil, not between the two.
  EXPECT_TRUE(within_bounds(e, 200.0, 29.0, 0.012))
      << e.value_si[0] << " " << e.value_si[1] / kDegToRad << " " << e.value_si[2];
}

/// The stream with each sample's sigma understated by `factor`, as a noise
/// model that leaves slip noise and model error out would.
std::vector<FitSample> with_optimistic_sigma(std::vector<FitSample> stream, double factor) {
  for (FitSample& s : stream) {
    for (double& sigma : s.sigma) sigma /= factor;
  }
  return stream;
}

// With an optimistic noise model the window's chi2/dof settles near 2 and
// the estimate is never chi-square consistent; the change must still be
// found (z is normalised by that level), and no change before it.
TEST(OnlineEstimator, DetectsASoilChangeWhenTheNoiseModelIsOptimistic) {
  constexpr double kSigmaUnderstated = 1.4;  // chi2/dof ~ 2, as in HIL scenario 2
  const ModelConfig a = paper_config("table4_fjs1_wheel_a.toml");
  const ModelConfig b = loose_sand();
  OnlineEstimator est = make_estimator(test::fjs1_start(), test::iteration_bounded_settings());
  const std::vector<FitSample> on_a =
      with_optimistic_sigma(test::shuffled_stream(a, drive_spec(), 5, 0.0, 0.1), kSigmaUnderstated);
  drive(&est, on_a);
  ASSERT_TRUE(est.estimate().converged);
  ASSERT_FALSE(est.estimate().residual_consistent) << "the test needs an inconsistent noise model";
  ASSERT_TRUE(within_bounds(est.estimate(), 800.0, 37.2, 0.020));
  EXPECT_EQ(est.changes_detected(), 0u) << "a false alarm on one soil";
  test::SyntheticSpec spec = drive_spec();
  spec.seed = 99;
  drive(&est, with_optimistic_sigma(test::shuffled_stream(b, spec, 5, on_a.back().time_s + 0.1, 0.1), kSigmaUnderstated));
  EXPECT_GE(est.changes_detected(), 1u);
  const OnlineEstimate& e = est.estimate();
  EXPECT_TRUE(within_bounds(e, 200.0, 29.0, 0.012))
      << e.value_si[0] << " " << e.value_si[1] / kDegToRad << " " << e.value_si[2];
}

// The first window (low slips only) leaves c and phi poorly identified, so
// the first solve lands far from where the full drive's windows put them:
// too far for one Gauss-Newton step of theta and the linearised sinkages.
// Such a rejected tracking step must not leave the estimate where it was.
TEST(OnlineEstimator, LeavesAPoorFirstSolveWithinAFewUpdates) {
  // Without the fallback, 4 updates stood still and the 5th multi-start rescued it.
  constexpr int kUpdatesToReachTheBounds = 3;
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const OnlineSettings settings = test::iteration_bounded_settings();
  OnlineEstimator est = make_estimator(test::fjs1_start(), settings);
  test::SyntheticSpec poor = drive_spec();
  poor.slips = test::slip_range(0.02, 0.06, 0.02);
  std::vector<FitSample> first = test::shuffled_stream(truth, poor, 3, 0.0, 0.1);
  first.resize(static_cast<std::size_t>(settings.min_samples));
  drive(&est, first);
  ASSERT_EQ(est.estimate().solves, 1u);
  ASSERT_FALSE(within_bounds(est.estimate(), 800.0, 37.2, 0.020)) << "the first window is meant to be poor";
  const std::vector<FitSample> full = test::shuffled_stream(truth, drive_spec(), 2, first.back().time_s + 0.1, 0.1);
  int updates = 0;
  std::array<double, kMaxFreeParams> previous = est.estimate().value_si;
  for (const FitSample& s : full) {
    est.push(s);
    if (!est.solve_due() || !est.update()) continue;
    ++updates;
    const OnlineEstimate& e = est.estimate();
    EXPECT_NE(e.value_si, previous) << "update " << updates << " left the estimate where it was";
    previous = e.value_si;
    if (within_bounds(e, 800.0, 37.2, 0.020)) break;
  }
  const OnlineEstimate& e = est.estimate();
  EXPECT_LE(updates, kUpdatesToReachTheBounds);
  EXPECT_GE(e.tracking_fallbacks, 1u) << "the stream is meant to make a tracking step fail";
  EXPECT_TRUE(within_bounds(e, 800.0, 37.2, 0.020))
      << e.value_si[0] << " " << e.value_si[1] / kDegToRad << " " << e.value_si[2] << " after " << updates;
}

TEST(OnlineEstimator, ResetReturnsToThePriorAndEmptiesTheWindow) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const ModelConfig start = test::fjs1_start();
  OnlineEstimator est = make_estimator(start, test::iteration_bounded_settings());
  drive(&est, test::shuffled_stream(truth, drive_spec(), 1, 0.0, 0.1));
  ASSERT_TRUE(est.estimate().valid);
  est.reset();
  EXPECT_FALSE(est.estimate().valid);
  EXPECT_EQ(est.window_size(), 0);
  EXPECT_EQ(est.estimate().value_si[1], start.params[Param::kFrictionAngle]);
  EXPECT_FALSE(est.solve_due());
}

TEST(OnlineEstimator, RestartFromATimeKeepsTheLaterSamplesAndCountsNoChange) {
  // What the node does once its last axle has reached a detected change.
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const ModelConfig start = test::fjs1_start();
  OnlineEstimator est = make_estimator(start, test::iteration_bounded_settings());
  std::vector<FitSample> stream = test::shuffled_stream(truth, drive_spec(), 1, 0.0, 0.1);
  drive(&est, stream);
  ASSERT_TRUE(est.estimate().valid);
  const int before = est.window_size();
  const std::uint64_t changes = est.changes_detected();
  // The window's samples are the stream's last `before`, in time order.
  const double from_s = stream[stream.size() - static_cast<std::size_t>(before) / 4].time_s;
  int later = 0;
  for (std::size_t i = stream.size() - static_cast<std::size_t>(before); i < stream.size(); ++i) {
    later += stream[i].time_s >= from_s ? 1 : 0;
  }
  est.restart_from(from_s);
  EXPECT_EQ(est.window_size(), later);
  EXPECT_FALSE(est.estimate().valid) << "back to the prior";
  EXPECT_EQ(est.estimate().value_si[1], start.params[Param::kFrictionAngle]);
  EXPECT_FALSE(est.change_detector().ready()) << "re-armed";
  EXPECT_EQ(est.changes_detected(), changes) << "no change detected";
  est.restart_from(1e300);
  EXPECT_EQ(est.window_size(), 0);
}

TEST(OnlineEstimator, IsDeterministic) {
  const ModelConfig truth = paper_config("table4_fjs1_wheel_a.toml");
  const std::vector<FitSample> stream = test::shuffled_stream(truth, drive_spec(), 1, 0.0, 0.1);
  OnlineEstimator a = make_estimator(test::fjs1_start(), test::iteration_bounded_settings());
  OnlineEstimator b = make_estimator(test::fjs1_start(), test::iteration_bounded_settings());
  drive(&a, stream);
  drive(&b, stream);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.estimate().value_si[static_cast<std::size_t>(i)], b.estimate().value_si[static_cast<std::size_t>(i)]);
    EXPECT_EQ(a.estimate().std_si[static_cast<std::size_t>(i)], b.estimate().std_si[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(a.estimate().solves, b.estimate().solves);
}

TEST(OnlineEstimator, RejectsSettingsThatCannotWork) {
  OnlineEstimator est;
  OnlineSettings s = test::iteration_bounded_settings();
  s.min_samples = 2;  // 3 free parameters
  const FreeParameters free = FreeParameters::parse("c,phi,K");
  const ModelConfig start = test::fjs1_start();
  EXPECT_FALSE(est.init(start, free, weak_prior(free, start.params), NoiseConfig{}, s));
  EXPECT_FALSE(est.error().empty());
}

}  // namespace
}  // namespace wtim::estimator
