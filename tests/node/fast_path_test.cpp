// The fast path (issue 17, item 5): the triple buffer never tears, the
// latency histogram's percentiles are where it says, the feed-forward goes
// out on every raw sample once an estimate is tabulated, follows a commanded
// target slip, and the real-time settings fail soft.
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "node_test_support.h"
#include "pipeline.h"
#include "wtim/node/feed_forward_tabulator.h"
#include "wtim/node/latency_histogram.h"
#include "wtim/node/latest_value.h"
#include "wtim/node/real_time.h"

namespace wtim::node {
namespace {

struct Pair {
  std::int64_t a = 0, b = 0;  ///< b = 2 a: a torn read breaks it
  std::array<std::int64_t, 64> padding{};
};

TEST(LatestValue, AReaderNeverSeesATornOrOlderValue) {
  LatestValue<Pair> slot;
  constexpr std::int64_t kValues = 200000;
  std::thread writer([&] {
    for (std::int64_t i = 1; i <= kValues; ++i) {
      Pair& p = slot.back();
      p.a = i;
      p.padding.fill(i);
      p.b = 2 * i;
      slot.publish();
    }
  });
  std::int64_t last = 0, updates = 0;
  while (last < kValues) {
    if (!slot.update()) continue;
    const Pair& p = slot.front();
    ASSERT_EQ(p.b, 2 * p.a);
    ASSERT_EQ(p.padding[63], p.a);
    ASSERT_GE(p.a, last);
    last = p.a;
    ++updates;
  }
  writer.join();
  EXPECT_GT(updates, 0);
  EXPECT_FALSE(slot.update()) << "nothing new after the last value was taken";
}

TEST(LatencyHistogram, PercentilesLieWithinOneBinOfTheExactOnes) {
  std::mt19937_64 rng(3);
  std::lognormal_distribution<double> d(std::log(50e-6), 1.0);
  LatencyHistogram h;
  std::vector<double> xs;
  for (int i = 0; i < 20000; ++i) {
    xs.push_back(d(rng));
    h.add(xs.back());
  }
  std::sort(xs.begin(), xs.end());
  const double bin = std::pow(10.0, 1.0 / LatencyHistogram::kBinsPerDecade);  // one bin's ratio
  for (double p : {0.5, 0.9, 0.99, 0.999}) {
    const double exact = xs[static_cast<std::size_t>(p * (xs.size() - 1))];
    EXPECT_GE(h.percentile_s(p), exact / bin) << p;
    EXPECT_LE(h.percentile_s(p), exact * bin) << p;
  }
  EXPECT_EQ(h.max_s(), xs.back());
}

TEST(FastPath, AFeedForwardOnEveryRawSampleOnceAnEstimateIsTabulated) {
  test::Pipeline p(test::sim_config(), false);
  p.run(20.0);
  const FeedForwardPath& ff = p.loop.feed_forward_path();
  ASSERT_GT(ff.messages(), 1000u);
  EXPECT_GT(ff.without_table(), 0u) << "before the first estimate there is nothing to interpolate";
  const traction_ff_t& last = p.out.feed_forwards.back();
  EXPECT_GE(last.soil_estimate_sequence, 0);
  EXPECT_GT(last.source_utime, 0);
  for (int w = 0; w < last.num_wheels; ++w) {
    ASSERT_TRUE(last.valid[w]) << w;
    EXPECT_GT(last.optimal_slip_sigma[w], 0.0);
    EXPECT_GT(last.max_drawbar_pull_sigma_N[w], 0.0);
    EXPECT_GT(last.torque_for_target_slip_sigma_Nm[w], 0.0);
    EXPECT_EQ(last.target_slip[w], p.config.feed_forward.target_slip);
    EXPECT_EQ(last.load_N[w], p.config.static_load_N[static_cast<std::size_t>(w)]) << "no load sensor: static loads";
  }
  // Consecutive messages: one per sample, numbered without gaps.
  for (std::size_t i = 1; i < p.out.feed_forwards.size(); ++i) {
    ASSERT_EQ(p.out.feed_forwards[i].sequence, p.out.feed_forwards[i - 1].sequence + 1);
  }
}

TEST(FastPath, ItsTorqueFollowsACommandedTargetSlipAndRefusesABadOne) {
  test::Pipeline p(test::sim_config(), false);
  p.run(15.0);
  const traction_ff_t before = p.out.feed_forwards.back();
  command_t c{};
  c.command = command_t::COMMAND_SET_TARGET_SLIP;
  c.num_wheels = static_cast<std::int8_t>(p.config.wheels.num_wheels);
  for (int w = 0; w < c.num_wheels; ++w) c.target_slip[w] = 0.5;
  p.loop.on_command(c);
  p.run(1.0);
  const traction_ff_t after = p.out.feed_forwards.back();
  for (int w = 0; w < c.num_wheels; ++w) {
    EXPECT_EQ(after.target_slip[w], 0.5);
    EXPECT_GT(after.torque_for_target_slip_Nm[w], before.torque_for_target_slip_Nm[w]) << "more slip, more torque";
  }
  const std::uint64_t refused = p.loop.counters().input_rejects;
  c.target_slip[1] = 1.5;
  p.loop.on_command(c);
  c.target_slip[1] = 0.3;
  c.num_wheels = 9;
  p.loop.on_command(c);
  p.run(0.5);
  EXPECT_EQ(p.loop.counters().input_rejects, refused + 2);
  EXPECT_EQ(p.out.feed_forwards.back().target_slip[1], 0.5) << "a refused command changes nothing";
}

/// A request at the sim config's own soil, with a small covariance.
TableRequest request_at_config(const NodeConfig& c, std::int64_t sequence) {
  TableRequest r;
  r.model = estimator::FitModel{c.model.params, c.model.options, c.free, {}};
  for (int i = 0; i < c.free.size(); ++i) r.theta_si[static_cast<std::size_t>(i)] = c.model.params[c.free.id(i)];
  r.covariance_si = Eigen::MatrixXd::Identity(c.free.size(), c.free.size()) * 1e-6;
  r.estimate_sequence = sequence;
  return r;
}

TEST(FastPath, AClockedPathIsNotDueBeforeItsFirstMessage) {
  // Its thread waits until next_due_s(): one in the past before the first
  // table made it spin (ppoll with a zero timeout) until the first estimate.
  NodeConfig c = test::sim_config();
  c.rates.traction_ff_hz = 2.0;
  FeedForwardInputs inputs(c);
  FeedForwardPath path(c, &inputs);
  EXPECT_EQ(path.next_due_s(), std::numeric_limits<double>::infinity()) << "no table yet";
  traction_ff_t out;
  EXPECT_FALSE(path.on_clock(100.0, &out));
  EXPECT_EQ(path.next_due_s(), std::numeric_limits<double>::infinity());
  build_table(request_at_config(c, 1), feed_forward_grid(c), &inputs.table());
  ASSERT_TRUE(path.on_clock(100.0, &out));
  EXPECT_EQ(path.next_due_s(), 100.0 + 1.0 / c.rates.traction_ff_hz);
}

TEST(FeedForwardTabulator, BuildsOnItsOwnThreadAndTheNewestRequestWins) {
  // The estimation thread hands a request over and goes on; requests that
  // came while a build ran are superseded by the newest, never queued.
  const NodeConfig c = test::sim_config();
  FeedForwardInputs inputs(c);
  FeedForwardTabulator tabulator(&inputs, feed_forward_grid(c));
  constexpr int kRequests = 5;
  for (int i = 1; i <= kRequests; ++i) tabulator.request(request_at_config(c, i));
  tabulator.wait_idle();
  ASSERT_TRUE(inputs.table().update());
  EXPECT_EQ(inputs.table().front().estimate_sequence, kRequests) << "the newest one";
  EXPECT_GE(tabulator.built(), 1u);
  EXPECT_LE(tabulator.built(), static_cast<std::uint64_t>(kRequests));
  EXPECT_GT(tabulator.last_build_s(), 0.0);
  // The same table as one built in line, as a replay does.
  FeedForwardInputs in_line(c);
  build_table(request_at_config(c, kRequests), feed_forward_grid(c), &in_line.table());
  ASSERT_TRUE(in_line.table().update());
  const estimator::FeedForwardPoint a = inputs.table().front().at(60.0, 0.2), b = in_line.table().front().at(60.0, 0.2);
  ASSERT_TRUE(a.valid && b.valid);
  EXPECT_EQ(a.torque_Nm.value, b.torque_Nm.value);
  EXPECT_EQ(a.max_drawbar_N.value, b.max_drawbar_N.value);
}

TEST(FeedForwardTabulator, RunsBelowTheEstimationThread) {
  // After the first table, a table is a refresh the fast path can wait for:
  // its thread takes only the CPU that the estimator leaves (real_time.h,
  // kFeedForwardTableNice).
  const NodeConfig c = test::sim_config();
  FeedForwardInputs inputs(c);
  FeedForwardTabulator tabulator(&inputs, feed_forward_grid(c), c.real_time);
  tabulator.request(request_at_config(c, 1));
  tabulator.wait_idle();
  ASSERT_NE(tabulator.thread_id(), 0);
  errno = 0;
  const int nice = ::getpriority(PRIO_PROCESS, static_cast<id_t>(tabulator.thread_id()));
  ASSERT_EQ(errno, 0) << std::strerror(errno);
  EXPECT_EQ(nice, kFeedForwardTableNice);
  EXPECT_GT(kFeedForwardTableNice, c.real_time.estimation_nice);
}

TEST(RealTime, ASettingTheProcessMayNotUseIsALineNotAFailure) {
  RealTimeSettings rt;
  rt.cpus = {1000};  // no machine here has it
  std::vector<std::string> lines;
  std::thread t([&] { lines = apply_thread_real_time(rt, pthread_self(), "test"); });
  t.join();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("[node] cpu_affinity"), std::string::npos) << lines[0];
  EXPECT_TRUE(apply_thread_real_time(RealTimeSettings{}, pthread_self(), "test").empty()) << "nothing asked";
}

}  // namespace
}  // namespace wtim::node
