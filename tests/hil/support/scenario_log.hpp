// What a scenario run recorded, read back: the node's LCM messages (from
// lcm-logger's file, with lcm::LogFile and the generated types) and the bus
// (candump -L, with our reader).  Times of the scenario's criteria are bus
// time: seconds since the first frame on vcan0.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scenario.hpp"
#include "wtim/health_t.hpp"
#include "wtim/soil_estimate_t.hpp"
#include "wtim/traction_ff_t.hpp"

namespace wtim::hil {

struct ScenarioLog {
  std::vector<soil_estimate_t> estimates;
  std::vector<health_t> healths;
  std::vector<traction_ff_t> feed_forwards;
  std::vector<std::int64_t> encoder_frame_ns;  ///< kernel stamps of the ODrive encoder estimates: one per wheel sample
  std::size_t lcm_events = 0;
  std::size_t bus_frames = 0;         ///< frames candump recorded on vcan0
  std::size_t bus_malformed_lines = 0;
  std::int64_t bus_start_ns = 0;      ///< [ns] kernel stamp of the first frame
  std::int64_t bus_end_ns = 0;        ///< [ns] of the last

  /// [s] bus time of a message's utime-like stamp [us since the epoch].
  double bus_time_s(std::int64_t utime_us) const {
    return static_cast<double>(utime_us * 1000 - bus_start_ns) * 1e-9;
  }
  double bus_duration_s() const { return static_cast<double>(bus_end_ns - bus_start_ns) * 1e-9; }
};

/// Reads both logs of `run`; `error` says what could not be read.
ScenarioLog read_scenario_log(const ScenarioRun& run, std::string* error);

/// Frames the plant wrote to vcan0, from the JSON summary it prints at exit
/// (bus.transport.frames_written); nullopt if the summary is missing.
std::optional<std::int64_t> plant_frames_written(const std::filesystem::path& plant_out);

/// The node's summary line "latency ...: p50 X ms, p99 Y ms" (CAN frame to
/// the estimate that contains it), in ms.
struct NodeLatency {
  double p50_ms = 0.0;
  double p99_ms = 0.0;
};
std::optional<NodeLatency> node_latency(const std::filesystem::path& node_out);

/// The node's summary line's "N queue overflows": samples its bounded queue
/// dropped; nullopt if there is no summary.
std::optional<long> node_queue_overflows(const std::filesystem::path& node_out);

/// The node's summary line's "N CAN frames" and "N kernel drops": what its
/// reader received and what the socket's full queue lost, counted after the
/// reader stopped (the last WTIM_HEALTH in the LCM log may be older: the
/// logger can be stopped before it has read the node's final one).
struct NodeFrameCounts {
  std::int64_t received = 0;
  std::int64_t kernel_drops = 0;
};
std::optional<NodeFrameCounts> node_frame_counts(const std::filesystem::path& node_out);

}  // namespace wtim::hil
