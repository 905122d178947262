#include "wtim/node/can_front_end.h"

namespace wtim::node {

namespace {

drivers::odrive::DecoderConfig odrive_config(const drivers::WheelConfig& wheels) {
  drivers::odrive::DecoderConfig c;
  c.node_mask = 0;
  for (std::size_t i = 0; i < wheels.num_wheels; ++i) {
    c.node_mask |= std::uint64_t{1} << (wheels.wheels[i].node_id & drivers::odrive::kMaxNodeId);
  }
  return c;
}

drivers::cia402::DecoderConfig cia402_config(const NodeConfig& config) {
  drivers::cia402::DecoderConfig c = config.can.cia402;
  c.node_mask = {0, 0};
  for (std::size_t i = 0; i < config.wheels.num_wheels; ++i) {
    const std::uint8_t n = config.wheels.wheels[i].node_id;
    c.node_mask[n / 64] |= std::uint64_t{1} << (n % 64);
  }
  return c;
}

}  // namespace

CanFrontEnd::CanFrontEnd(const NodeConfig& config)
    : protocol_(config.can.protocol),
      odrive_(odrive_config(config.wheels)),
      cia402_(cia402_config(config)),
      assembler_(config.wheels),
      gap_ns_(static_cast<std::int64_t>(config.timeouts.wheel_stale_s * 1e9)) {
  wheel_of_node_.fill(-1);
  for (std::size_t i = 0; i < config.wheels.num_wheels; ++i) {
    wheel_of_node_[config.wheels.wheels[i].node_id & 0x7F] = static_cast<int>(config.wheels.wheels[i].wheel_index);
  }
}

bool CanFrontEnd::handle(const drivers::CanFrame& frame, drivers::WheelMeasurement& out) {
  ++stats_.frames_received;
  if (frame.error) {
    drivers::BusErrorEvent event;
    if (drivers::decode_error_frame(frame, event)) bus_.apply(event);
    stats_.bus_state = bus_.state();
    stats_.bus_off_count = bus_.bus_off_count();
    stats_.restart_count = bus_.restart_count();
    stats_.error_frames = bus_.error_frame_count();
    return false;
  }
  const bool done = protocol_ == Protocol::kOdrive ? handle_odrive(frame, out) : handle_cia402(frame, out);
  if (done) ++stats_.measurements;
  stats_.skewed_pairs = assembler_.skewed_pairs();
  stats_.unmapped_nodes = assembler_.unmapped_nodes();
  return done;
}

void CanFrontEnd::count(const drivers::DecodeStatus& status) {
  if (status.ok()) {
    ++stats_.frames_accepted;
  } else {
    stats_.rejected.add(status.reason);
  }
}

void CanFrontEnd::heard_from(std::uint8_t node_id, std::int64_t time_ns) {
  const int wheel = wheel_of_node_[node_id & 0x7F];
  if (wheel < 0) return;
  const std::int64_t last_ns = stats_.last_frame_ns[static_cast<std::size_t>(wheel)];
  if (last_ns != 0 && time_ns - last_ns > gap_ns_) ++stats_.wheel_frame_gaps[static_cast<std::size_t>(wheel)];
  stats_.last_frame_ns[static_cast<std::size_t>(wheel)] = time_ns;
  ++stats_.wheel_frames[static_cast<std::size_t>(wheel)];
}

bool CanFrontEnd::handle_odrive(const drivers::CanFrame& frame, drivers::WheelMeasurement& out) {
  drivers::odrive::Message m;
  const drivers::DecodeStatus status = odrive_.decode(frame, m);
  count(status);
  if (!status.ok()) return false;
  heard_from(m.node_id, frame.timestamp_ns);
  if (m.command == drivers::odrive::Command::kHeartbeat) {
    const int wheel = wheel_of_node_[m.node_id & 0x7F];
    if (wheel >= 0) {
      const auto w = static_cast<std::size_t>(wheel);
      using drivers::odrive::kAxisStateClosedLoop;
      if (stats_.axis_state[w] == kAxisStateClosedLoop && m.heartbeat.axis_state != kAxisStateClosedLoop) {
        ++stats_.drive_resets[w];
      }
      stats_.axis_state[w] = m.heartbeat.axis_state;
      stats_.axis_error[w] = m.heartbeat.axis_error;
    }
  }
  return assembler_.update(m, out);
}

bool CanFrontEnd::handle_cia402(const drivers::CanFrame& frame, drivers::WheelMeasurement& out) {
  drivers::cia402::Sample s;
  const drivers::DecodeStatus status = cia402_.decode(frame, s);
  count(status);
  if (!status.ok()) return false;
  heard_from(s.node_id, frame.timestamp_ns);
  return assembler_.update(s, out);
}

}  // namespace wtim::node
