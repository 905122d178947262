// Everything the CAN-reading thread does with a frame: bus errors to the bus
// state, data frames through the protocol decoder, speed and torque paired
// into wheel measurements, and the watchdog's per-wheel frame times.
// Fixed-size state, no allocation, no locks: the reader thread owns it and
// hands copies of CanStats to the rest of the node.
#pragma once

#include <array>
#include <cstdint>

#include "wtim/drivers/bus_event.hpp"
#include "wtim/drivers/cia402_tpdo.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/drivers/wheel_measurement.hpp"
#include "wtim/node/node_config.h"

namespace wtim::node {

/// A trivially copyable snapshot of the front end's counters and state.
struct CanStats {
  drivers::BusState bus_state = drivers::BusState::kErrorActive;
  std::uint64_t bus_off_count = 0;
  std::uint64_t restart_count = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t frames_received = 0;  ///< every frame read, error frames included
  std::uint64_t frames_accepted = 0;  ///< decoded by the protocol decoder
  drivers::RejectCounters rejected{};
  std::uint64_t measurements = 0;     ///< speed + torque pairs completed
  std::uint64_t skewed_pairs = 0;     ///< pairs refused for their time skew
  std::uint64_t unmapped_nodes = 0;
  std::array<std::int64_t, drivers::kMaxWheels> last_frame_ns{};  ///< 0: never heard from
  std::array<std::uint64_t, drivers::kMaxWheels> wheel_frames{};  ///< decoded frames of each wheel's drive
  /// Silences between two frames of a wheel longer than wheel_stale_s, by
  /// their kernel stamps: seen when the frames resume, however busy the
  /// estimation thread (which runs the live watchdog) was at the time.
  std::array<std::uint64_t, drivers::kMaxWheels> wheel_frame_gaps{};
  /// Times each drive's heartbeat left closed-loop control (a reboot, an
  /// error, someone else's command): the drive, not the bus, is at fault.
  std::array<std::uint64_t, drivers::kMaxWheels> drive_resets{};
  std::array<std::uint8_t, drivers::kMaxWheels> axis_state{};     ///< ODrive heartbeat state
  std::array<std::uint32_t, drivers::kMaxWheels> axis_error{};
};

class CanFrontEnd {
 public:
  explicit CanFrontEnd(const NodeConfig& config);
  /// Handles one received frame; true (and `out` filled) when it completes
  /// a wheel measurement.
  bool handle(const drivers::CanFrame& frame, drivers::WheelMeasurement& out);
  const CanStats& stats() const { return stats_; }

 private:
  bool handle_odrive(const drivers::CanFrame& frame, drivers::WheelMeasurement& out);
  bool handle_cia402(const drivers::CanFrame& frame, drivers::WheelMeasurement& out);
  void count(const drivers::DecodeStatus& status);
  void heard_from(std::uint8_t node_id, std::int64_t time_ns);

  Protocol protocol_;
  drivers::odrive::Decoder odrive_;
  drivers::cia402::Decoder cia402_;
  drivers::WheelAssembler assembler_;
  drivers::BusStateTracker bus_;
  std::array<int, 128> wheel_of_node_{};  ///< -1: not ours
  std::int64_t gap_ns_ = 0;               ///< wheel_stale_s
  CanStats stats_;
};

}  // namespace wtim::node
