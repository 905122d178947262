// The rover as the plant of the onboard node (issue 7, scenario 3): after
// every physics step, the drives' CAN frames go into a candump -L log and
// the other sensors' messages into an LCM log file, both on one clock
// (hil.epoch_s + simulated time), so that
//
//   wtim-node --config CFG --replay DIR/bus.log --replay-lcm DIR/inputs.lcmlog
//
// replays the run as if the node had been on the rover.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "wtim/drivers/candump_log.hpp"
#include "wtim/vehicle/hil_drives.h"
#include "wtim/vehicle/hil_inputs.h"

namespace wtim::vehicle {

struct HilLogCounts {
  std::uint64_t frames_written = 0;
  std::uint64_t frames_refused = 0;  ///< frames the candump writer could not format
  std::uint64_t lcm_events = 0;
  std::uint64_t lcm_failures = 0;
};

class HilLogs {
 public:
  /// Opens `can_log_path` and `lcm_log_path` for writing; throws
  /// std::runtime_error naming the file.  `spec.hil` must be enabled.
  HilLogs(const VehicleSpec& spec, const std::string& can_log_path, const std::string& lcm_log_path);

  /// Call after each Simulation::step().
  void record(const Simulation& sim);
  HilLogCounts counts() const;
  double bus_time_s(const Simulation& sim) const { return epoch_s_ + sim.time_s(); }

 private:
  class CandumpSink : public plant::FrameSink {
   public:
    CandumpSink(std::ostream& out, std::string interface) : writer_(out), interface_(std::move(interface)) {}
    void send(const drivers::CanFrame& frame) override { writer_.write(frame, interface_); }
    const drivers::CandumpWriter& writer() const { return writer_; }

   private:
    drivers::CandumpWriter writer_;
    std::string interface_;
  };

  double epoch_s_;
  std::ofstream can_out_;
  std::unique_ptr<CandumpSink> can_sink_;
  std::unique_ptr<lcm::LogFile> lcm_log_;
  DriveEmulator drives_;
  InputEmulator inputs_;
};

}  // namespace wtim::vehicle
