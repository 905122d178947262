#include "run_loop.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>

#include "wtim/plant/truth_csv.h"

namespace wtim::plant_tool {

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_signal(int /*signal*/) { g_stop = 1; }

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// A periodic deadline that skips what it missed instead of bunching up.
struct Every {
  double period_s;
  double next_s;
  bool due(double now_s) {
    if (period_s <= 0.0 || now_s < next_s) return false;
    next_s = std::max(next_s + period_s, now_s);
    return true;
  }
};

void read_bus(drivers::FdTransport& can, plant::WheelPlant& plant, plant::FrameSink& sink, double now_s,
              RunResult* result) {
  drivers::CanFrame frame;
  for (;;) {
    const drivers::ReadResult r = can.read(frame);
    if (r.status == drivers::ReadStatus::kWouldBlock) return;
    if (r.status != drivers::ReadStatus::kFrame) {
      ++result->read_failures;
      if (r.status == drivers::ReadStatus::kClosed || r.status == drivers::ReadStatus::kSystemError) return;
      continue;
    }
    ++result->frames_read;
    plant.on_frame(frame, now_s, sink);
  }
}

void wait_tick(drivers::FdTransport* can, double tick_s) {
  const int tick_ms = std::max(1, static_cast<int>(tick_s * 1e3));
  if (can != nullptr) {
    can->wait_readable(tick_ms);
  } else {
    std::this_thread::sleep_for(std::chrono::milliseconds(tick_ms));
  }
}

}  // namespace

double realtime_s() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

RunResult run(plant::WheelPlant& plant, plant::FaultInjector& injector, drivers::FdTransport* can, lcm::LCM* lcm,
              std::ostream* truth_csv, const RunOptions& options, PublishCounters* published) {
  install_signal_handlers();
  RunResult result;
  const double start_s = realtime_s();
  Every inputs{options.inputs_hz > 0.0 ? 1.0 / options.inputs_hz : 0.0, start_s};
  Every truth{options.truth_hz > 0.0 ? 1.0 / options.truth_hz : 0.0, start_s};
  bool rebooted = false;
  if (truth_csv != nullptr) plant::write_truth_csv_header(*truth_csv);
  injector.start(start_s);
  for (double now_s = start_s; g_stop == 0; now_s = realtime_s()) {
    if (options.duration_s > 0.0 && now_s - start_s >= options.duration_s) break;
    if (can != nullptr) read_bus(*can, plant, injector, now_s, &result);
    if (!rebooted && options.reboot_at_s >= 0.0 && now_s - start_s >= options.reboot_at_s) {
      plant.reboot(options.reboot_wheel, now_s, options.reboot_ms * 1e-3);
      rebooted = true;
    }
    plant.step(now_s, injector);
    injector.poll(now_s);
    if (lcm != nullptr && inputs.due(now_s)) publish_inputs(*lcm, plant.inputs(), plant.config(), published);
    if (truth_csv != nullptr && truth.due(now_s)) {
      for (std::size_t i = 0; i < plant.num_wheels(); ++i) plant::write_truth_csv_row(*truth_csv, plant, i);
      result.truth_rows += plant.num_wheels();
    }
    wait_tick(can, options.tick_s);
  }
  injector.flush();
  result.interrupted = g_stop != 0;
  result.run_s = realtime_s() - start_s;
  return result;
}

}  // namespace wtim::plant_tool
