// wtim-node's run loop: wires a CAN source (a SocketCAN interface, or a
// simulator of wtim::sim: can_source.h), the CAN reader thread, the
// estimation loop and LCM together, until the duration ends or a signal
// arrives.
#pragma once

#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "wtim/node/fast_path.h"
#include "wtim/node/node_config.h"

namespace wtim::node {

class CanSource;

struct RunOptions {
  double duration_s = 0.0;          ///< 0: until stopped
  std::string lcm_url;              ///< overrides [node] lcm_url when not empty
  bool print_estimates = true;      ///< one line per published soil estimate
  std::string estimates_csv;        ///< also write every soil estimate to this CSV, if set
  const std::atomic<bool>* stop = nullptr;  ///< set by SIGINT/SIGTERM
};

/// What a replay could not use, each kind counted and its first place named
/// (issue 14, item 8): nothing a log holds is dropped without a word.
struct ReplayLosses {
  std::uint64_t frames = 0;                ///< CAN frames read from the candump log
  std::uint64_t malformed_lines = 0;       ///< candump lines that are not frames
  std::uint64_t frames_time_backwards = 0;  ///< frames whose log time runs behind the latest
  std::size_t first_backwards_line = 0;    ///< 0: none
  std::uint64_t time_jumps = 0;            ///< jumps of log time beyond --replay-max-gap
  std::uint64_t lcm_events = 0;            ///< valid events of the LCM log
  std::uint64_t lcm_corrupt = 0;           ///< corrupt LCM events skipped
  std::uint64_t lcm_bytes_skipped = 0;
};

/// What a run did, for the exit summary and tests.
struct RunSummary {
  double wall_s = 0.0;
  double cpu_s = 0.0;  ///< user + system time of the process
  std::uint64_t frames_received = 0;
  std::uint64_t measurements = 0;
  std::uint64_t samples_used = 0;   ///< into the estimator: block means (sample_period_s), not single samples
  double sample_period_s = 0.0;     ///< [s] of a block mean; 0: every sample enters alone
  std::uint64_t soil_estimates = 0;
  std::uint64_t messages_published = 0;
  std::uint64_t publish_failures = 0;
  std::uint64_t queue_overflows = 0;
  std::uint64_t kernel_drops = 0;  ///< frames the socket's full receive queue lost (SO_RXQ_OVFL)
  /// From the newest CAN frame an estimate contains to its publication [s],
  /// every estimate: the block still open, the queue, and the solve.
  std::vector<double> estimate_latency_s;
  double latency_percentile_s(double p) const;
  /// WTIM_TRACTION_FF of the fast path; its latencies only when live
  /// (a replay runs it at log time).
  FastPathSummary fast_path;
  bool fast_path_live = false;
  double feed_forward_table_s = 0.0;  ///< the last tabulation of the feed-forward, on the estimation thread
  bool replay = false;  ///< the run was a replay: `replay_losses` is filled
  ReplayLosses replay_losses;
};

/// Runs the node.  Returns the process exit code (0 ok, 1 runtime failure);
/// messages for the user go to `err`, estimates to `out`.
int run_node(const NodeConfig& config, const RunOptions& options, CanSource& can, std::ostream& out,
             std::ostream& err, RunSummary* summary = nullptr);

/// User + system CPU time of the process so far [s] (getrusage), for the
/// summary's CPU line of a live run and of a replay.
double process_cpu_s();

/// The exit summary: counters, the estimate's latency p50/p99 (first: the
/// HIL parser reads that line), the fast path's latency and wake-up jitter,
/// CPU use, and for a replay what the logs held that could not be used.
void print_summary(const RunSummary& s, std::ostream& out);

}  // namespace wtim::node
