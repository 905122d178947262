#include "wtim/node/replay.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <ostream>
#include <thread>
#include <vector>

#include "monitored_sink.h"
#include "wtim/drivers/candump_log.hpp"
#include "wtim/io/lcm_log.h"
#include "wtim/node/can_front_end.h"
#include "wtim/node/estimation_loop.h"
#include "wtim/node/lcm_bus.h"

namespace wtim::node {

namespace {

constexpr double kNoTimeLimit_s = 1e6;

/// The two logs as one time-ordered stream.
class MergedLogs {
 public:
  MergedLogs(std::istream& can, LcmLogReader* lcm) : can_(can), lcm_(lcm) {
    advance_can();
    advance_lcm();
  }
  bool done() const { return !has_frame_ && !has_event_; }
  bool next_is_frame() const {
    if (!has_frame_) return false;
    return !has_event_ || record_.frame.time_s() <= utime_to_s(event_.timestamp_us);
  }
  double next_time_s() const { return next_is_frame() ? record_.frame.time_s() : utime_to_s(event_.timestamp_us); }
  const drivers::CanFrame& frame() const { return record_.frame; }
  const LcmLogEvent& event() const { return event_; }
  /// The candump line of the next frame.
  std::size_t line_number() const { return can_.lines_read(); }
  void pop() { next_is_frame() ? advance_can() : advance_lcm(); }
  /// The candump lines that were not frames, in order.
  const std::vector<drivers::CandumpReader::Error>& malformed() const { return malformed_; }

 private:
  void advance_can() {
    for (;;) {
      const auto o = can_.next(record_);
      if (o == drivers::CandumpReader::Outcome::kRecord) {
        has_frame_ = true;
        return;
      }
      if (o == drivers::CandumpReader::Outcome::kEnd) {
        has_frame_ = false;
        return;
      }
      malformed_.push_back(can_.last_error());
    }
  }
  void advance_lcm() { has_event_ = lcm_ != nullptr && lcm_->next(&event_); }

  std::vector<drivers::CandumpReader::Error> malformed_;
  drivers::CandumpReader can_;
  LcmLogReader* lcm_;
  drivers::CandumpRecord record_;
  bool has_frame_ = false;
  LcmLogEvent event_;
  bool has_event_ = false;
};

constexpr double kPaceSlice_s = 0.05;  ///< the longest sleep between looks at the stop flag

/// Sleeps until `log_elapsed_s` of log time are due at `speed`, waking on the stop flag.
void pace(double log_elapsed_s, std::chrono::steady_clock::time_point wall_t0, double speed,
          const std::atomic<bool>* stop) {
  if (speed <= 0.0) return;
  const auto due = wall_t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(log_elapsed_s / speed));
  const auto slice = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(kPaceSlice_s));
  while (!(stop != nullptr && stop->load())) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= due) return;
    std::this_thread::sleep_until(std::min(due, now + slice));
  }
}

}  // namespace

int run_replay(const NodeConfig& live_config, const ReplayOptions& replay, const RunOptions& options,
               std::ostream& out, std::ostream& err, RunSummary* summary_out) {
  // A replay is deterministic: the solver stops on its iteration budget
  // only, never on the wall clock (which the live node needs).
  NodeConfig config = live_config;
  config.online.budget.max_solver_time_s = kNoTimeLimit_s;
  config.online.acquisition_budget.max_solver_time_s = kNoTimeLimit_s;
  RunSummary local;
  RunSummary& summary = summary_out != nullptr ? *summary_out : local;
  std::ifstream can_in(replay.can_log);
  if (!can_in) {
    err << "wtim-node: --replay: cannot open '" << replay.can_log << "'\n";
    return 1;
  }
  // The project's own reader: liblcm's crashed on a corrupt header (issue 14).
  std::unique_ptr<LcmLogReader> lcm_log;
  if (!replay.lcm_log.empty()) {
    lcm_log = std::make_unique<LcmLogReader>();
    std::string error;
    if (!lcm_log->open(replay.lcm_log, &error)) {
      err << "wtim-node: --replay-lcm: " << error << "\n";
      return 1;
    }
  }
  NodeOutputs outputs;
  if (!outputs.open(config, options, out, err, &summary)) return 1;
  LcmBus& bus = outputs.bus;
  EstimationLoop& loop = outputs.loop;
  CanFrontEnd front_end(config);
  MergedLogs logs(can_in, lcm_log.get());
  const auto wall_t0 = std::chrono::steady_clock::now();
  const double cpu_t0 = process_cpu_s();
  const double log_t0 = logs.done() ? 0.0 : logs.next_time_s();
  double t = log_t0;
  double skipped_s = 0.0;  // log time jumped over (beyond max_gap_s), left out of the pacing
  // Frames whose log time runs behind the latest one: the estimator gates
  // them out (time not increasing), so they are counted and named here.
  double latest_frame_s = -1e300;
  ReplayLosses& losses = summary.replay_losses;  // counted here, carried by health_t and the summary
  drivers::WheelMeasurement m;
  while (!logs.done() && !(options.stop != nullptr && options.stop->load())) {
    const double previous = t;
    t = logs.next_time_s();
    if (t - previous > replay.max_gap_s) {
      err << "wtim-node: " << (logs.next_is_frame() ? replay.can_log : replay.lcm_log) << ": "
          << (logs.next_is_frame() ? "line " + std::to_string(logs.line_number()) : std::string("an event"))
          << ": log time jumps +" << (t - previous) << " s (beyond --replay-max-gap " << replay.max_gap_s
          << " s): not slept through\n";
      skipped_s += t - previous;
      ++losses.time_jumps;
    }
    if (options.duration_s > 0.0 && t - log_t0 - skipped_s >= options.duration_s) break;
    pace(t - log_t0 - skipped_s, wall_t0, replay.speed, options.stop);
    if (logs.next_is_frame()) {
      ++losses.frames;
      if (t < latest_frame_s) {
        if (losses.frames_time_backwards++ == 0) losses.first_backwards_line = logs.line_number();
      } else {
        latest_frame_s = t;
      }
      if (front_end.handle(logs.frame(), m)) loop.on_measurement(m);
    } else {
      const LcmLogEvent& e = logs.event();
      dispatch_input(config.channels, e.channel, e.data.data(), e.data.size(), &loop);
    }
    logs.pop();
    NodeCounters& counters = loop.counters();  // health_t carries the losses as they happen
    counters.replay_malformed_lines = logs.malformed().size();
    counters.replay_frames_time_backwards = losses.frames_time_backwards;
    counters.replay_time_jumps = losses.time_jumps;
    counters.replay_lcm_corrupt_events = lcm_log ? lcm_log->corruptions().size() : 0;
    loop.tick(t, front_end.stats());
  }
  loop.flush(t, front_end.stats());
  for (const drivers::CandumpReader::Error& e : logs.malformed()) {
    err << "wtim-node: " << replay.can_log << ":" << e.line_number << ": skipped, "
        << drivers::log_line_error_name(e.reason) << "\n";
  }
  const std::size_t corrupt = lcm_log ? lcm_log->corruptions().size() : 0;
  for (std::size_t i = 0; i < corrupt; ++i) {
    const LcmLogCorruption& c = lcm_log->corruptions()[i];
    err << "wtim-node: " << replay.lcm_log << ": byte " << c.offset << ": corrupt (" << c.reason << "), skipped "
        << c.skipped_bytes << " bytes to the next valid event\n";
  }
  if (lcm_log && lcm_log->events_read() == 0) {
    err << "wtim-node: " << replay.lcm_log << ": no valid LCM event in " << lcm_log->bytes_skipped() << " bytes\n";
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  // One thread and no queue: the process's CPU time is the replay's, and
  // queue_overflows stays 0 (there is no queue to overflow).
  summary.cpu_s = process_cpu_s() - cpu_t0;
  summary.frames_received = front_end.stats().frames_received;
  summary.measurements = front_end.stats().measurements;
  summary.samples_used = loop.counters().samples_used;
  summary.sample_period_s = config.sample_rate_hz > 0.0 ? 1.0 / config.sample_rate_hz : 0.0;
  summary.soil_estimates = static_cast<std::uint64_t>(loop.soil_estimates_published());
  summary.messages_published = bus.published();
  summary.publish_failures = bus.publish_failures();
  summary.replay = true;
  summary.fast_path.messages = loop.feed_forward_path().messages();
  summary.fast_path.without_table = loop.feed_forward_path().without_table();
  summary.feed_forward_table_s = loop.feed_forward_table_build_s();
  losses.malformed_lines = logs.malformed().size();
  losses.lcm_events = lcm_log ? lcm_log->events_read() : 0;
  losses.lcm_corrupt = corrupt;
  losses.lcm_bytes_skipped = lcm_log ? lcm_log->bytes_skipped() : 0;
  const std::uint64_t frames = losses.frames, backwards = losses.frames_time_backwards;
  if (backwards > 0) {
    err << "wtim-node: " << replay.can_log << ": " << (frames - backwards) << " of " << frames
        << " frames usable (time runs backwards at line " << losses.first_backwards_line << ")\n";
  }
  if (frames > 0 && static_cast<double>(frames - backwards) < replay.min_usable * static_cast<double>(frames)) {
    return kReplayMostlyUnusable;
  }
  return logs.malformed().empty() && corrupt == 0 ? 0 : kReplaySkippedInput;
}

}  // namespace wtim::node
