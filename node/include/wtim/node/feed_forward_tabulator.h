// Builds the fast path's feed-forward table on a thread of its own.
//
// A table is 9 loads x 23 target slips, each with a maximum-drawbar search:
// 10 ms on the host, 0.3-0.9 s under TCG.  Built on the estimation thread
// after each estimate, it held every sample that came meanwhile out of the
// next solve, and that estimate was then as old as the build (HIL scenario
// 5: the first table, 0.94 s, made the second estimate 1.3 s old, over the
// 1 s limit in about a third of the runs).  Here the estimation thread
// hands over a copy of the estimate and goes on; the worker builds the
// newest one it has (an older request is superseded, never queued) into the
// table's back buffer and publishes it.  A replay keeps building in line
// (EstimationLoop), so that its output does not depend on timing.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "wtim/estimator/feed_forward.h"
#include "wtim/node/fast_path.h"
#include "wtim/node/node_config.h"

namespace wtim::node {

/// What a table is built from: a copy, so that the estimator can move on.
struct TableRequest {
  estimator::FitModel model;
  std::array<double, estimator::kMaxFreeParams> theta_si{};
  Eigen::MatrixXd covariance_si;
  estimator::DataRange range;
  std::int64_t estimate_sequence = 0;
};

class FeedForwardTabulator {
 public:
  /// The thread builds the first table at rt's estimation_nice: until then
  /// the fast path has nothing to send.  Every later table, a refresh, is
  /// built at kFeedForwardTableNice (real_time.h), below the estimation
  /// thread.  Both yield to the fast path (at the default priority its p99
  /// on the 2-core host rose from 0.1 to 0.2-0.8 ms).
  FeedForwardTabulator(FeedForwardInputs* inputs, estimator::FeedForwardGrid grid, RealTimeSettings rt = {});
  ~FeedForwardTabulator();
  FeedForwardTabulator(const FeedForwardTabulator&) = delete;
  FeedForwardTabulator& operator=(const FeedForwardTabulator&) = delete;

  /// The newest estimate to tabulate; replaces one not yet started.
  void request(TableRequest r);
  /// Waits until every request so far is built (tests, shutdown).
  void wait_idle();
  double last_build_s() const { return last_build_s_.load(std::memory_order_relaxed); }
  /// The worker thread's Linux thread id (0 until it has started).
  long thread_id() const { return tid_.load(std::memory_order_relaxed); }
  std::uint64_t built() const { return built_.load(std::memory_order_relaxed); }

 private:
  void run();

  FeedForwardInputs* inputs_;
  estimator::FeedForwardGrid grid_;
  RealTimeSettings rt_;
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  TableRequest pending_;
  bool has_pending_ = false, busy_ = false, stop_ = false;
  std::atomic<double> last_build_s_{0.0};
  std::atomic<std::uint64_t> built_{0};
  std::atomic<long> tid_{0};
  std::thread thread_;  ///< last: started once the rest is set up
};

/// Builds `r`'s table into `table`'s back buffer and publishes it.
void build_table(const TableRequest& r, const estimator::FeedForwardGrid& grid,
                 LatestValue<estimator::FeedForwardTable>* table);

}  // namespace wtim::node
