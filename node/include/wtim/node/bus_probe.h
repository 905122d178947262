// wtim-node --probe (issue 17, bring-up): listen to the bus for a while,
// then say what is on it and what the config needs that is not.
//
// Passive: it sends nothing.  Every frame goes through the node's own front
// end (bus state, error counters, decoder rejections) and is counted by
// node id and message type.  What the config needs, per wheel:
//   - ODrive CAN Simple: Heartbeat and Get_Encoder_Estimates, and Get_Iq
//     (torque from current, unless [can] request_iq_hz makes the node ask
//     for it) or Get_Torques (torque_source = "drive");
//   - CiA 402: each configured TPDO of the wheel's node.
// The report is one JSON object (docs/bringup.md); complete() says whether
// every needed message was seen at least twice (a rate needs two).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "wtim/drivers/bus_event.hpp"
#include "wtim/drivers/can_frame.hpp"
#include "wtim/node/can_front_end.h"
#include "wtim/node/can_source.h"
#include "wtim/node/node_config.h"

namespace wtim::node {

/// A message type on the bus: its protocol name and the node that sent it.
struct ProbeKey {
  int node_id = -1;  ///< -1: not a node's message (error frames, other ids)
  std::string type;  ///< e.g. "heartbeat", "encoder_estimates", "tpdo1", "cmd_0x1f"
  bool operator<(const ProbeKey& o) const { return std::tie(node_id, type) < std::tie(o.node_id, o.type); }
};

struct ProbeCount {
  std::uint64_t frames = 0;
  std::int64_t first_ns = 0, last_ns = 0;
  /// Frames per second between the first and the last (0 with one frame).
  double rate_hz() const;
};

class BusProbe {
 public:
  explicit BusProbe(const NodeConfig& config);
  void add(const drivers::CanFrame& frame);
  /// Every message the config needs, seen at least twice.
  bool complete() const;
  nlohmann::json report(double listened_s) const;

 private:
  ProbeKey classify(const drivers::CanFrame& frame) const;
  /// What each wheel's drive must send: (node id, type) pairs.
  std::map<ProbeKey, int> needed() const;  ///< value: the wheel index

  const NodeConfig& config_;
  CanFrontEnd front_end_;
  std::map<ProbeKey, ProbeCount> counts_;
  /// The controller's transmit and receive error counters, from the newest
  /// error frame that carried them (CAN_ERR_CNT); -1 until one has.
  int tx_error_count_ = -1, rx_error_count_ = -1;
};

/// wtim-node --probe's exit code when something the config needs is missing.
constexpr int kProbeIncomplete = 6;

/// Listens on `can` for `seconds` (or until *stop), then prints the report
/// on `out`: 0 when complete, kProbeIncomplete when not.
int run_probe(const NodeConfig& config, double seconds, CanSource& can, std::ostream& out,
              const std::atomic<bool>* stop);

}  // namespace wtim::node
