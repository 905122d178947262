// ODrive "CAN Simple" protocol: the cyclic messages the estimator needs, and
// the requests we send.
//
// Arbitration id = node_id << 5 | cmd_id (11-bit), payload little-endian,
// floats IEEE-754 binary32.  Layouts per ODrive's CAN protocol documentation:
//   0x01 Heartbeat               u32 axis_error, u8 axis_state, u8 procedure_result,
//                                u8 trajectory_done (bit 0)
//   0x09 Get_Encoder_Estimates   f32 pos [rev], f32 vel [rev/s]
//   0x0D Set_Input_Vel           f32 input_vel [rev/s], f32 input_torque_ff [N.m]
//   0x14 Get_Iq                  f32 iq_setpoint [A], f32 iq_measured [A]
//   0x17 Get_Bus_Voltage_Current f32 bus_voltage [V], f32 bus_current [A]
//   0x1C Get_Torques             f32 torque_target [N.m], f32 torque_estimate [N.m]
#pragma once

#include <cstdint>
#include <initializer_list>

#include "wtim/drivers/can_frame.hpp"
#include "wtim/drivers/decode_tally.hpp"
#include "wtim/drivers/reject_reason.hpp"

namespace wtim::drivers::odrive {

constexpr unsigned kCommandBits = 5;
constexpr std::uint32_t kCommandMask = (1U << kCommandBits) - 1U;  ///< 0x1F
constexpr std::uint8_t kMaxNodeId = 0x3F;  ///< 6 bits left of the 11-bit id
constexpr std::size_t kNumNodeIds = kMaxNodeId + 1;

enum class Command : std::uint8_t {
  kHeartbeat = 0x01,
  kGetEncoderEstimates = 0x09,
  kSetInputVel = 0x0D,
  kGetIq = 0x14,
  kGetBusVoltageCurrent = 0x17,
  kGetTorques = 0x1C,
};

/// Payload length [bytes] of each message above: all are 8.
constexpr std::uint8_t kPayloadBytes = 8;

constexpr std::uint32_t arbitration_id(std::uint8_t node_id, Command command) {
  return (static_cast<std::uint32_t>(node_id) << kCommandBits) | static_cast<std::uint32_t>(command);
}
constexpr std::uint8_t node_of(std::uint32_t id) { return static_cast<std::uint8_t>(id >> kCommandBits); }
constexpr std::uint8_t command_of(std::uint32_t id) { return static_cast<std::uint8_t>(id & kCommandMask); }

/// ODrive AxisState values the heartbeat carries (those we act on).
constexpr std::uint8_t kAxisStateUndefined = 0;  ///< before the first heartbeat, or firmware starting
constexpr std::uint8_t kAxisStateIdle = 1;
constexpr std::uint8_t kAxisStateClosedLoop = 8;

struct Heartbeat {
  std::uint32_t axis_error = 0;     ///< ODrive AxisError bit field
  std::uint8_t axis_state = 0;      ///< ODrive AxisState (8 = closed loop control)
  std::uint8_t procedure_result = 0;
  bool trajectory_done = false;
};

struct EncoderEstimates {
  float position_rev = 0.0F;       ///< [rev] motor side
  float velocity_rev_s = 0.0F;     ///< [rev/s] motor side
};

struct Iq {
  float setpoint_A = 0.0F;  ///< [A] commanded q-axis current
  float measured_A = 0.0F;  ///< [A] measured q-axis current
};

struct BusVoltageCurrent {
  float voltage_V = 0.0F;  ///< [V] DC bus
  float current_A = 0.0F;  ///< [A] DC bus, positive when drawing power
};

struct Torques {
  float target_Nm = 0.0F;    ///< [N.m] motor side
  float estimate_Nm = 0.0F;  ///< [N.m] motor side, from Iq and the torque constant
};

/// One decoded message.  A tagged struct rather than a variant so that a
/// reader sees every field, and decoding writes into caller storage.
struct Message {
  Command command = Command::kHeartbeat;  ///< says which member below is valid
  std::uint8_t node_id = 0;
  std::int64_t timestamp_ns = 0;  ///< [ns] the frame's receive time
  Heartbeat heartbeat;
  EncoderEstimates encoder;
  Iq iq;
  BusVoltageCurrent bus;
  Torques torques;
};

/// Plausibility limits; a value beyond them is counted as kOutOfRange.
/// Defaults are generous for a wheel drive: they catch garbage, not faults.
struct Limits {
  float max_abs_velocity_rev_s = 500.0F;  ///< [rev/s] 30000 rpm
  float max_abs_position_rev = 1.0e7F;    ///< [rev]
  float max_abs_current_A = 300.0F;       ///< [A]
  float max_bus_voltage_V = 120.0F;       ///< [V]
  float max_abs_torque_Nm = 200.0F;       ///< [N.m] motor side
};

struct DecoderConfig {
  /// Which node ids are ours; frames from others are kUnknownNode.
  std::uint64_t node_mask = ~std::uint64_t{0};
  Limits limits;

  void accept_only(std::initializer_list<std::uint8_t> nodes) {
    node_mask = 0;
    for (std::uint8_t n : nodes) node_mask |= std::uint64_t{1} << (n & kMaxNodeId);
  }
};

/// Decodes received frames.  Allocation-free; each rejected frame is counted.
class Decoder {
 public:
  explicit Decoder(const DecoderConfig& config = DecoderConfig{}) : config_(config) {}

  /// Decodes `frame` into `out` when accepted; `out` is untouched otherwise.
  DecodeStatus decode(const CanFrame& frame, Message& out);

  const RejectCounters& rejects() const { return tally_.rejects(); }
  std::uint64_t accepted() const { return tally_.accepted(); }

 private:
  DecodeStatus reject(RejectReason reason) { return tally_.reject(reason); }
  DecodeStatus decode_payload(Command command, const CanFrame& frame, Message& out) const;

  DecoderConfig config_;
  DecodeTally tally_;
};

/// An RTR request for a cyclic message (e.g. Get_Encoder_Estimates).  Its DLC
/// is the response's length, as ODrive expects.
CanFrame encode_request(std::uint8_t node_id, Command command);

/// Set_Input_Vel.  Returns false (frame untouched) for a node id beyond 6
/// bits or a non-finite value, which must never reach a motor.
bool encode_set_input_vel(std::uint8_t node_id, float velocity_rev_s, float torque_ff_Nm, CanFrame& out);

/// Set_Axis_State (command 0x07), which the drivetrain calibration sends to
/// leave the drives idle.  Not a member of Command: that enum lists what the
/// decoder reads and the plant serves, and this is neither.
constexpr std::uint8_t kSetAxisStateCommand = 0x07;
/// Set_Axis_State with the requested state (e.g. kAxisStateIdle) in bytes
/// 0..3 (little-endian).
/// False (frame untouched) for a node id beyond 6 bits.
bool encode_set_axis_state(std::uint8_t node_id, std::uint32_t state, CanFrame& out);

/// Encoders for the cyclic messages, used by the simulated plant and tests.
CanFrame encode_heartbeat(std::uint8_t node_id, const Heartbeat& heartbeat);
CanFrame encode_encoder_estimates(std::uint8_t node_id, const EncoderEstimates& encoder);
CanFrame encode_iq(std::uint8_t node_id, const Iq& iq);
CanFrame encode_bus_voltage_current(std::uint8_t node_id, const BusVoltageCurrent& bus);
CanFrame encode_torques(std::uint8_t node_id, const Torques& torques);

}  // namespace wtim::drivers::odrive
