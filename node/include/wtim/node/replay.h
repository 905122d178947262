// wtim-node --replay: a candump -L log of the CAN bus, with an optional LCM
// log of the non-CAN inputs (ground speed, loads, drawbar, sinkage,
// commands), merged by timestamp and run through the same front end and
// estimation loop as the live node, in one thread, at recorded time.  The
// same logs give the same estimates: the solver is bounded by iterations,
// not by its live time budget.
#pragma once

#include <iosfwd>
#include <string>

#include "wtim/node/node.h"

namespace wtim::node {

struct ReplayOptions {
  std::string can_log;  ///< candump -L
  std::string lcm_log;  ///< lcm-logger file; empty: CAN only
  double speed = 0.0;   ///< 1 = recorded speed, 2 = twice as fast, 0 = as fast as possible
  /// A jump of log time forward by more than this is reported with its line
  /// and not slept through (one bad timestamp once hung the paced replay).
  double max_gap_s = 10.0;
  /// Below this fraction of frames usable (log time not running backwards),
  /// the replay exits 4 naming the first line where time went back.
  double min_usable = 0.5;
};

/// Exit code of a replay whose frames were mostly unusable.
constexpr int kReplayMostlyUnusable = 4;
/// Exit code of a replay that finished but skipped malformed lines or corrupt
/// LCM events (3 is a config error; docs/interfaces.md has the table).
constexpr int kReplaySkippedInput = 5;

/// Replays and publishes like run_node.  Returns 0, 1 on a runtime failure
/// (unreadable file), kReplaySkippedInput when a log has malformed lines or
/// corrupt LCM events (they are reported with their line numbers or byte
/// offsets and skipped, never silently), kReplayMostlyUnusable when fewer
/// than min_usable of the frames were usable.  `summary->replay_losses`
/// counts each kind.
int run_replay(const NodeConfig& config, const ReplayOptions& replay, const RunOptions& options, std::ostream& out,
               std::ostream& err, RunSummary* summary = nullptr);

}  // namespace wtim::node
