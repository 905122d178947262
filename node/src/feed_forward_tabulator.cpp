#include "wtim/node/feed_forward_tabulator.h"

#include "wtim/node/real_time.h"

#include <pthread.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <utility>

namespace wtim::node {

void build_table(const TableRequest& r, const estimator::FeedForwardGrid& grid,
                 LatestValue<estimator::FeedForwardTable>* table) {
  estimator::EstimateView view;
  view.model = &r.model;
  view.theta_si = r.theta_si.data();
  view.covariance_si = r.covariance_si;
  view.range = r.range;
  estimator::FeedForwardTable& t = table->back();
  t.build(view, grid);
  t.estimate_sequence = r.estimate_sequence;
  table->publish();
}

FeedForwardTabulator::FeedForwardTabulator(FeedForwardInputs* inputs, estimator::FeedForwardGrid grid,
                                           RealTimeSettings rt)
    : inputs_(inputs), grid_(std::move(grid)), rt_(rt), thread_([this] { run(); }) {}

FeedForwardTabulator::~FeedForwardTabulator() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void FeedForwardTabulator::request(TableRequest r) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    pending_ = std::move(r);
    has_pending_ = true;
  }
  wake_.notify_one();
}

void FeedForwardTabulator::wait_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  idle_.wait(lock, [this] { return !has_pending_ && !busy_; });
}

void FeedForwardTabulator::run() {
  pthread_setname_np(pthread_self(), "wtim-ff-table");
  // Raising a nice value needs no privilege: neither call fails, and the
  // second (after the first table) cannot be undone, which is the point.
  (void)lower_estimation_priority(rt_);
  tid_.store(static_cast<long>(::syscall(SYS_gettid)), std::memory_order_relaxed);
  TableRequest r;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || has_pending_; });
      if (stop_) return;
      r = std::move(pending_);
      has_pending_ = false;
      busy_ = true;
    }
    const auto t0 = std::chrono::steady_clock::now();
    build_table(r, grid_, &inputs_->table());
    last_build_s_.store(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                        std::memory_order_relaxed);
    if (built_.fetch_add(1, std::memory_order_relaxed) == 0) {
      (void)set_calling_thread_nice(kFeedForwardTableNice, "the feed-forward table's nice value");
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
    }
    idle_.notify_all();
  }
}

}  // namespace wtim::node
