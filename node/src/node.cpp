#include "wtim/node/node.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <memory>
#include <optional>
#include <ostream>

#include "wtim/node/can_reader.h"
#include "wtim/node/can_source.h"
#include "wtim/node/estimation_loop.h"
#include "wtim/node/fast_path.h"
#include "wtim/node/lcm_bus.h"
#include "wtim/node/real_time.h"
#include "monitored_sink.h"

namespace wtim::node {

namespace {

constexpr int kLcmWait_ms = 2;  ///< the estimation loop's idle wait for LCM input

double now_s() { return static_cast<double>(realtime_ns()) * 1e-9; }

}  // namespace

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

double RunSummary::latency_percentile_s(double p) const {
  if (estimate_latency_s.empty()) return 0.0;
  std::vector<double> v = estimate_latency_s;
  const auto k = static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(p * (v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

int run_node(const NodeConfig& config, const RunOptions& options, CanSource& can, std::ostream& out,
             std::ostream& err, RunSummary* summary_out) {
  RunSummary local;
  RunSummary& summary = summary_out != nullptr ? *summary_out : local;
  NodeOutputs outputs;
  if (!outputs.open(config, options, out, err, &summary)) return 1;
  LcmBus& bus = outputs.bus;
  EstimationLoop& loop = outputs.loop;
  bus.subscribe_inputs(&loop);
  LcmFeedForwardSink ff_sink;
  std::string error;
  if (!ff_sink.open(options.lcm_url.empty() ? config.lcm_url : options.lcm_url, config.channels,
                    &loop.feed_forward_inputs(), config.wheels.num_wheels, &error, &bus)) {
    err << "wtim-node: " << error << "\n";
    return 1;
  }
  FastPathThread fast(config, &loop.feed_forward_inputs(), &ff_sink);
  loop.feed_forward_on_thread();
  CanReader reader(config, &can.transport());
  reader.set_fast_path(&fast);
  for (const std::string& line : apply_process_real_time(config.real_time)) err << "wtim-node: " << line << "\n";
  if (!fast.start() || !reader.start()) {
    err << "wtim-node: cannot start the CAN reader and fast-path threads\n";
    return 1;
  }
  for (const std::string& line : apply_thread_real_time(config.real_time, reader.handle(), CanReader::kThreadName)) {
    err << "wtim-node: " << line << "\n";
  }
  for (const std::string& line : apply_thread_real_time(config.real_time, fast.handle(), FastPathThread::kThreadName)) {
    err << "wtim-node: " << line << "\n";
  }
  can.start();
  // Last, so that no thread above inherits it: the estimation thread yields to the fast path.
  for (const std::string& line : lower_estimation_priority(config.real_time)) err << "wtim-node: " << line << "\n";

  const double t0 = now_s(), cpu0 = process_cpu_s();
  double cpu_mark = cpu0, wall_mark = t0;
  bool lcm_failed = false;
  drivers::WheelMeasurement m;
  for (;;) {
    const double t = now_s();
    if (options.stop != nullptr && options.stop->load()) break;
    if (options.duration_s > 0.0 && t - t0 >= options.duration_s) break;
    if (!bus.handle(kLcmWait_ms)) {
      if (options.stop != nullptr && options.stop->load()) break;  // the signal interrupted select()
      err << "wtim-node: LCM receive failed; stopping\n";
      lcm_failed = true;
      break;
    }
    can.poll_inputs(&loop.inputs());
    while (reader.pop(m)) loop.on_measurement(m);
    const ReaderCounters rc = reader.counters();
    NodeCounters& nc = loop.counters();
    nc.queue_overflows = rc.queue_overflows;
    nc.kernel_drops = rc.transport.kernel_drops;
    nc.transport_errors = rc.transport.bad_size + rc.transport.truncated + rc.transport.malformed +
                          rc.transport.read_errors;
    if (t - wall_mark >= 1.0) {
      const double cpu = process_cpu_s();
      loop.set_cpu_load((cpu - cpu_mark) / (t - wall_mark));
      cpu_mark = cpu, wall_mark = t;
    }
    loop.tick(now_s(), reader.stats());
  }
  // Shutdown: stop the sources, take what is queued, publish what is pending.
  can.stop();
  reader.stop();
  fast.stop();
  while (reader.pop(m)) loop.on_measurement(m);
  const CanStats stats = reader.stats();
  loop.flush(now_s(), stats);

  summary.wall_s = now_s() - t0;
  summary.cpu_s = process_cpu_s() - cpu0;
  summary.frames_received = stats.frames_received;
  summary.measurements = stats.measurements;
  summary.samples_used = loop.counters().samples_used;
  summary.sample_period_s = config.sample_rate_hz > 0.0 ? 1.0 / config.sample_rate_hz : 0.0;
  summary.soil_estimates = static_cast<std::uint64_t>(loop.soil_estimates_published());
  summary.messages_published = bus.published() + ff_sink.published();
  summary.fast_path = fast.summary();
  summary.fast_path_live = true;
  summary.feed_forward_table_s = loop.feed_forward_table_build_s();
  summary.publish_failures = bus.publish_failures() + summary.fast_path.publish_failures;
  summary.queue_overflows = reader.counters().queue_overflows + summary.fast_path.queue_overflows;
  summary.kernel_drops = reader.counters().transport.kernel_drops;
  return lcm_failed ? 1 : 0;  // what was pending is published, but the run failed
}

namespace {

/// What "used" counts: the estimator takes block means, so far fewer than
/// the wheel samples without any being lost.
std::string used_means(const RunSummary& s) {
  if (!(s.sample_period_s > 0.0)) return " (each wheel sample alone)";
  std::ostringstream o;
  o << " (block means of " << std::setprecision(3) << s.sample_period_s << " s per wheel, not losses)";
  return o.str();
}

void print_fast_path(const RunSummary& s, std::ostream& out) {
  const FastPathSummary& f = s.fast_path;
  if (s.fast_path_live) {
    out << std::setprecision(3) << "latency, CAN frame -> WTIM_TRACTION_FF: p50 " << 1e3 * f.latency.percentile_s(0.5)
        << " ms, p99 " << 1e3 * f.latency.percentile_s(0.99) << " ms\n";
  }
  out << "fast path: " << f.messages << " WTIM_TRACTION_FF, " << f.without_table
      << " samples before the first estimate, table built in " << std::setprecision(1)
      << 1e3 * s.feed_forward_table_s << " ms";
  if (s.fast_path_live) {
    const LatencyHistogram& w = f.wakeup;
    out << "; wake-up after the CAN frame (" << w.count() << " samples) p50 " << std::setprecision(0)
        << 1e6 * w.percentile_s(0.5) << " us, p90 " << 1e6 * w.percentile_s(0.9) << " us, p99 "
        << 1e6 * w.percentile_s(0.99) << " us, p99.9 " << 1e6 * w.percentile_s(0.999) << " us, max "
        << 1e6 * w.max_s() << " us";
  }
  out << "\n";
}

}  // namespace

void print_summary(const RunSummary& s, std::ostream& out) {
  out << std::fixed << std::setprecision(3) << "summary: " << s.wall_s << " s, CPU " << s.cpu_s << " s ("
      << std::setprecision(1) << 100.0 * s.cpu_s / std::max(s.wall_s, 1e-9) << " % of one core); "
      << s.frames_received << " CAN frames, " << s.measurements << " wheel samples, " << s.samples_used << " used"
      << used_means(s) << "; " << s.soil_estimates << " soil estimates, " << s.messages_published << " LCM messages ("
      << s.publish_failures << " failed); " << s.queue_overflows << " queue overflows, "
      << s.kernel_drops << " kernel drops\n"
      << std::setprecision(2) << "latency, newest CAN frame in an estimate -> its publication: p50 "
      << 1e3 * s.latency_percentile_s(0.5) << " ms, p99 " << 1e3 * s.latency_percentile_s(0.99) << " ms\n";
  print_fast_path(s, out);
  if (!s.replay) return;
  const ReplayLosses& l = s.replay_losses;
  out << "replay: " << l.frames << " CAN frames read, " << l.malformed_lines << " malformed lines, "
      << l.frames_time_backwards << " frames with time running backwards";
  if (l.first_backwards_line > 0) out << " (first at line " << l.first_backwards_line << ")";
  out << ", " << l.time_jumps << " time jumps beyond --replay-max-gap; " << l.lcm_events << " LCM events, "
      << l.lcm_corrupt << " corrupt (" << l.lcm_bytes_skipped << " bytes skipped)\n";
}

}  // namespace wtim::node
