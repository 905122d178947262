// The real-time loop of wtim-plant: frames from the bus to the plant, the
// plant stepped against the wall clock (CLOCK_REALTIME, the clock of kernel
// frame stamps), its inputs on LCM, its truth to CSV, until the duration or
// SIGINT/SIGTERM.
#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>

#include <lcm/lcm-cpp.hpp>

#include "lcm_inputs.h"
#include "wtim/drivers/fd_transport.hpp"
#include "wtim/plant/fault_injector.h"
#include "wtim/plant/wheel_plant.h"

namespace wtim::plant_tool {

struct RunOptions {
  double duration_s = 0.0;    ///< [s] 0: until a signal
  double tick_s = 0.001;      ///< [s] longest wait between steps
  double inputs_hz = 100.0;   ///< LCM publishing rate of the robot inputs
  double truth_hz = 10.0;     ///< truth CSV rows per wheel
  double reboot_at_s = -1.0;  ///< [s] since the start; < 0: no reboot
  std::size_t reboot_wheel = 0;
  double reboot_ms = 1000.0;
};

struct RunResult {
  double run_s = 0.0;  ///< [s] wall-clock time run
  std::uint64_t frames_read = 0;
  std::uint64_t read_failures = 0;  ///< by reason in the transport's counters
  std::uint64_t truth_rows = 0;
  bool interrupted = false;  ///< ended by SIGINT/SIGTERM
};

/// Current CLOCK_REALTIME [s since the Unix epoch].
double realtime_s();

RunResult run(plant::WheelPlant& plant, plant::FaultInjector& injector, drivers::FdTransport* can, lcm::LCM* lcm,
              std::ostream* truth_csv, const RunOptions& options, PublishCounters* published);

}  // namespace wtim::plant_tool
