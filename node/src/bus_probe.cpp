#include "wtim/node/bus_probe.h"

#include <chrono>
#include <cstdio>
#include <ostream>

#include "wtim/drivers/odrive_can_simple.hpp"

namespace wtim::node {

namespace {

constexpr std::uint64_t kFramesForARate = 2;

std::string hex_name(const char* prefix, unsigned value) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%s0x%02x", prefix, value);
  return buf;
}

/// CAN Simple: arbitration id = node_id << 5 | cmd_id.
std::string odrive_type(unsigned cmd) {
  using drivers::odrive::Command;
  switch (static_cast<Command>(cmd)) {
    case Command::kHeartbeat: return "heartbeat";
    case Command::kGetEncoderEstimates: return "encoder_estimates";
    case Command::kSetInputVel: return "set_input_vel";
    case Command::kGetIq: return "iq";
    case Command::kGetBusVoltageCurrent: return "bus_voltage_current";
    case Command::kGetTorques: return "torques";
  }
  return hex_name("cmd_", cmd);
}

/// CANopen: COB-ID = function code + node id (7 bits).
std::string canopen_type(unsigned function_code) {
  switch (function_code) {
    case 0x080: return "emcy";
    case 0x180: return "tpdo1";
    case 0x280: return "tpdo2";
    case 0x380: return "tpdo3";
    case 0x480: return "tpdo4";
    case 0x580: return "sdo_tx";
    case 0x600: return "sdo_rx";
    case 0x700: return "heartbeat";
  }
  return hex_name("fc_", function_code);
}

}  // namespace

double ProbeCount::rate_hz() const {
  if (frames < kFramesForARate || last_ns <= first_ns) return 0.0;
  return static_cast<double>(frames - 1) / (static_cast<double>(last_ns - first_ns) * 1e-9);
}

BusProbe::BusProbe(const NodeConfig& config) : config_(config), front_end_(config) {}

ProbeKey BusProbe::classify(const drivers::CanFrame& f) const {
  if (f.error) return {-1, "error_frame"};
  if (f.extended) return {-1, "extended_id"};
  if (config_.can.protocol == Protocol::kOdrive) {
    const unsigned node = f.id >> 5, cmd = f.id & 0x1F;
    return {static_cast<int>(node), odrive_type(cmd) + (f.remote ? "_request" : "")};
  }
  if (f.id == 0x000) return {-1, "nmt"};
  if (f.id == 0x080) return {-1, "sync"};
  return {static_cast<int>(f.id & 0x7F), canopen_type(f.id & 0x780)};
}

std::map<ProbeKey, int> BusProbe::needed() const {
  std::map<ProbeKey, int> out;
  for (std::size_t i = 0; i < config_.wheels.num_wheels; ++i) {
    const drivers::WheelChannel& w = config_.wheels.wheels[i];
    const int node = w.node_id, wheel = w.wheel_index;
    if (config_.can.protocol == Protocol::kOdrive) {
      out[{node, "heartbeat"}] = wheel;
      out[{node, "encoder_estimates"}] = wheel;
      if (config_.wheels.torque_source == drivers::TorqueSource::kFromDriveEstimate) {
        out[{node, "torques"}] = wheel;
      } else if (!(config_.can.request_iq_hz > 0.0)) {
        out[{node, "iq"}] = wheel;  // cyclic (iq_msg_rate_ms); else the node asks for it
      }
      continue;
    }
    for (std::size_t t = 0; t < config_.can.cia402.num_tpdos; ++t) {
      out[{node, canopen_type(config_.can.cia402.tpdos[t].cob_id_base & 0x780)}] = wheel;
    }
  }
  return out;
}

void BusProbe::add(const drivers::CanFrame& frame) {
  drivers::WheelMeasurement unused;
  front_end_.handle(frame, unused);
  drivers::BusErrorEvent e;
  if (drivers::decode_error_frame(frame, e) && e.has_error_counters) {
    tx_error_count_ = e.tx_error_count;
    rx_error_count_ = e.rx_error_count;
  }
  ProbeCount& c = counts_[classify(frame)];
  if (c.frames == 0) c.first_ns = frame.timestamp_ns;
  c.last_ns = frame.timestamp_ns;
  ++c.frames;
}

bool BusProbe::complete() const {
  for (const auto& [key, wheel] : needed()) {
    const auto it = counts_.find(key);
    if (it == counts_.end() || it->second.frames < kFramesForARate) return false;
  }
  return true;
}

nlohmann::json BusProbe::report(double listened_s) const {
  using nlohmann::json;
  json nodes = json::object();
  json other = json::array();
  for (const auto& [key, c] : counts_) {
    const json entry = {{"type", key.type}, {"frames", c.frames}, {"rate_hz", c.rate_hz()}};
    if (key.node_id < 0) {
      other.push_back(entry);
    } else {
      nodes[std::to_string(key.node_id)].push_back(entry);
    }
  }
  json expected = json::array(), missing = json::array();
  for (const auto& [key, wheel] : needed()) {
    const auto it = counts_.find(key);
    const std::uint64_t frames = it == counts_.end() ? 0 : it->second.frames;
    const json e = {{"wheel", wheel},
                    {"node_id", key.node_id},
                    {"type", key.type},
                    {"frames", frames},
                    {"rate_hz", it == counts_.end() ? 0.0 : it->second.rate_hz()}};
    expected.push_back(e);
    if (frames < kFramesForARate) missing.push_back(e);
  }
  const CanStats& s = front_end_.stats();
  json rejected = json::object();
  for (std::size_t r = 0; r < drivers::kNumRejectReasons; ++r) {
    const auto n = s.rejected[static_cast<drivers::RejectReason>(r)];
    if (n > 0) rejected[drivers::reject_reason_name(static_cast<drivers::RejectReason>(r))] = n;
  }
  return {{"protocol", config_.can.protocol == Protocol::kOdrive ? "odrive" : "cia402"},
          {"interface", config_.can.interface},
          {"listened_s", listened_s},
          {"complete", complete()},
          {"nodes", nodes},
          {"other", other},
          {"expected", expected},
          {"missing", missing},
          {"bus",
           {{"state", drivers::bus_state_name(s.bus_state)},
            {"frames", s.frames_received},
            {"error_frames", s.error_frames},
            {"bus_off_count", s.bus_off_count},
            {"restarts", s.restart_count},
            // The controller's counters (error-active below 128, bus-off at 256
            // transmit errors); null until an error frame has carried them.
            {"tx_error_count", tx_error_count_ < 0 ? nlohmann::json() : nlohmann::json(tx_error_count_)},
            {"rx_error_count", rx_error_count_ < 0 ? nlohmann::json() : nlohmann::json(rx_error_count_)},
            {"decoded", s.frames_accepted},
            {"rejected", rejected},
            {"unmapped_nodes", s.unmapped_nodes}}}};
}

int run_probe(const NodeConfig& config, double seconds, CanSource& can, std::ostream& out,
              const std::atomic<bool>* stop) {
  constexpr int kWait_ms = 20;  // bounds the reaction to a stop request
  BusProbe probe(config);
  drivers::FdTransport& bus = can.transport();
  can.start();
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed_s = [&t0] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  while (elapsed_s() < seconds && !(stop != nullptr && stop->load())) {
    if (!bus.wait_readable(kWait_ms)) continue;
    drivers::CanFrame frame;
    while (bus.read(frame).status == drivers::ReadStatus::kFrame) probe.add(frame);
  }
  can.stop();
  out << probe.report(elapsed_s()).dump(2) << "\n";
  return probe.complete() ? 0 : kProbeIncomplete;
}

}  // namespace wtim::node
