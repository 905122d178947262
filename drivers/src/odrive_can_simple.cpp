#include "wtim/drivers/odrive_can_simple.hpp"

#include <cmath>

#include "wtim/drivers/little_endian.hpp"

namespace wtim::drivers::odrive {

namespace {

constexpr std::size_t kFirstFloat = 0;   // byte offset of the first f32
constexpr std::size_t kSecondFloat = 4;  // byte offset of the second f32
constexpr std::size_t kAxisStateByte = 4;
constexpr std::size_t kProcedureResultByte = 5;
constexpr std::size_t kTrajectoryDoneByte = 6;
constexpr std::uint8_t kTrajectoryDoneBit = 0x01;

bool within(float value, float max_abs) { return std::fabs(value) <= max_abs; }

struct FloatPair {
  float first;
  float second;
};

FloatPair load_pair(const CanFrame& frame) {
  return {load_f32_le(&frame.data[kFirstFloat]), load_f32_le(&frame.data[kSecondFloat])};
}

bool finite_pair(const FloatPair& p) { return std::isfinite(p.first) && std::isfinite(p.second); }

bool is_decoded_command(std::uint8_t cmd) {
  switch (static_cast<Command>(cmd)) {
    case Command::kHeartbeat:
    case Command::kGetEncoderEstimates:
    case Command::kGetIq:
    case Command::kGetBusVoltageCurrent:
    case Command::kGetTorques:
      return true;
    case Command::kSetInputVel:
      return false;  // a command to a motor, not telemetry
  }
  return false;
}

CanFrame make_frame(std::uint8_t node_id, Command command) {
  CanFrame frame;
  frame.id = arbitration_id(node_id & kMaxNodeId, command);
  frame.len = kPayloadBytes;
  return frame;
}

CanFrame float_pair_frame(std::uint8_t node_id, Command command, float first, float second) {
  CanFrame frame = make_frame(node_id, command);
  store_f32_le(&frame.data[kFirstFloat], first);
  store_f32_le(&frame.data[kSecondFloat], second);
  return frame;
}

}  // namespace

DecodeStatus Decoder::decode(const CanFrame& frame, Message& out) {
  if (const auto reason = not_a_classic_data_frame(frame)) return reject(*reason);
  const std::uint8_t node = node_of(frame.id);
  if ((config_.node_mask & (std::uint64_t{1} << node)) == 0) return reject(RejectReason::kUnknownNode);
  const std::uint8_t cmd = command_of(frame.id);
  if (!is_decoded_command(cmd)) return reject(RejectReason::kUnknownCommand);
  if (frame.len != kPayloadBytes) return reject(RejectReason::kWrongLength);
  Message decoded;
  decoded.command = static_cast<Command>(cmd);
  decoded.node_id = node;
  decoded.timestamp_ns = frame.timestamp_ns;
  const DecodeStatus status = decode_payload(decoded.command, frame, decoded);
  if (!status.ok()) return reject(status.reason);
  out = decoded;
  tally_.accept();
  return status;
}

DecodeStatus Decoder::decode_payload(Command command, const CanFrame& frame, Message& out) const {
  const Limits& lim = config_.limits;
  if (command == Command::kHeartbeat) {
    out.heartbeat.axis_error = load_u32_le(&frame.data[0]);
    out.heartbeat.axis_state = frame.data[kAxisStateByte];
    out.heartbeat.procedure_result = frame.data[kProcedureResultByte];
    out.heartbeat.trajectory_done = (frame.data[kTrajectoryDoneByte] & kTrajectoryDoneBit) != 0;
    return DecodeStatus::Accepted();
  }
  const FloatPair p = load_pair(frame);
  if (!finite_pair(p)) return DecodeStatus::Rejected(RejectReason::kNotFinite);
  bool in_range = true;
  switch (command) {
    case Command::kGetEncoderEstimates:
      out.encoder = {p.first, p.second};
      in_range = within(p.first, lim.max_abs_position_rev) && within(p.second, lim.max_abs_velocity_rev_s);
      break;
    case Command::kGetIq:
      out.iq = {p.first, p.second};
      in_range = within(p.first, lim.max_abs_current_A) && within(p.second, lim.max_abs_current_A);
      break;
    case Command::kGetBusVoltageCurrent:
      out.bus = {p.first, p.second};
      // A negative bus voltage is a wiring or decoding fault, never a reading.
      in_range = p.first >= 0.0F && p.first <= lim.max_bus_voltage_V && within(p.second, lim.max_abs_current_A);
      break;
    case Command::kGetTorques:
      out.torques = {p.first, p.second};
      in_range = within(p.first, lim.max_abs_torque_Nm) && within(p.second, lim.max_abs_torque_Nm);
      break;
    case Command::kHeartbeat:
    case Command::kSetInputVel:
      return DecodeStatus::Rejected(RejectReason::kUnknownCommand);
  }
  return in_range ? DecodeStatus::Accepted() : DecodeStatus::Rejected(RejectReason::kOutOfRange);
}

CanFrame encode_request(std::uint8_t node_id, Command command) {
  CanFrame frame = make_frame(node_id, command);
  frame.remote = true;
  return frame;
}

bool encode_set_input_vel(std::uint8_t node_id, float velocity_rev_s, float torque_ff_Nm, CanFrame& out) {
  if (node_id > kMaxNodeId || !std::isfinite(velocity_rev_s) || !std::isfinite(torque_ff_Nm)) return false;
  out = float_pair_frame(node_id, Command::kSetInputVel, velocity_rev_s, torque_ff_Nm);
  return true;
}

bool encode_set_axis_state(std::uint8_t node_id, std::uint32_t state, CanFrame& out) {
  if (node_id > kMaxNodeId) return false;
  CanFrame frame;
  frame.id = static_cast<std::uint32_t>(node_id) << 5 | kSetAxisStateCommand;
  frame.len = kPayloadBytes;
  store_u32_le(&frame.data[0], state);
  out = frame;
  return true;
}

CanFrame encode_heartbeat(std::uint8_t node_id, const Heartbeat& heartbeat) {
  CanFrame frame = make_frame(node_id, Command::kHeartbeat);
  store_u32_le(&frame.data[0], heartbeat.axis_error);
  frame.data[kAxisStateByte] = heartbeat.axis_state;
  frame.data[kProcedureResultByte] = heartbeat.procedure_result;
  frame.data[kTrajectoryDoneByte] = heartbeat.trajectory_done ? kTrajectoryDoneBit : 0;
  return frame;
}

CanFrame encode_encoder_estimates(std::uint8_t node_id, const EncoderEstimates& encoder) {
  return float_pair_frame(node_id, Command::kGetEncoderEstimates, encoder.position_rev, encoder.velocity_rev_s);
}

CanFrame encode_iq(std::uint8_t node_id, const Iq& iq) {
  return float_pair_frame(node_id, Command::kGetIq, iq.setpoint_A, iq.measured_A);
}

CanFrame encode_bus_voltage_current(std::uint8_t node_id, const BusVoltageCurrent& bus) {
  return float_pair_frame(node_id, Command::kGetBusVoltageCurrent, bus.voltage_V, bus.current_A);
}

CanFrame encode_torques(std::uint8_t node_id, const Torques& torques) {
  return float_pair_frame(node_id, Command::kGetTorques, torques.target_Nm, torques.estimate_Nm);
}

}  // namespace wtim::drivers::odrive
