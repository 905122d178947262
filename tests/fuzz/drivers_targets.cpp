// The drivers' targets: the decoders, the candump line, the raw frame.
#include "fuzz_targets.hpp"

#include <cmath>
#include <cstring>
#include <string_view>

#include "wtim/drivers/candump_log.hpp"
#include "wtim/drivers/cia402_tpdo.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/drivers/raw_frame.hpp"
#include "promise.hpp"

namespace wtim::fuzz {

using namespace wtim::drivers;  // NOLINT: the targets speak the drivers' types throughout

namespace {

// Bytes 0-3: id, byte 4: flags (extended, remote, error, fd), byte 5: len,
// the rest: data.  Every field combination is reachable, consistent or not.
CanFrame frame_from_bytes(const std::uint8_t* data, std::size_t size) {
  CanFrame f;
  if (size < 6) return f;
  std::uint32_t id = 0;
  std::memcpy(&id, data, sizeof(id));
  f.extended = (data[4] & 0x01) != 0;
  f.remote = (data[4] & 0x02) != 0;
  f.error = (data[4] & 0x04) != 0;
  f.fd = (data[4] & 0x08) != 0;
  f.id = id & (f.extended ? kExtendedIdMask : kStandardIdMask);
  f.len = static_cast<std::uint8_t>(data[5] % (kCanFdMaxDataBytes + 1));
  const std::size_t n = std::min<std::size_t>(size - 6, kCanFdMaxDataBytes);
  std::memcpy(f.data.data(), data + 6, n);
  return f;
}

bool same_frame(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.extended != b.extended || a.remote != b.remote || a.error != b.error || a.fd != b.fd ||
      a.fd_flags != b.fd_flags || a.len != b.len) {
    return false;
  }
  return a.remote || std::memcmp(a.data.data(), b.data.data(), a.len) == 0;
}

}  // namespace

int odrive(const std::uint8_t* data, std::size_t size) {
  odrive::Decoder decoder;
  odrive::Message m;
  const CanFrame f = frame_from_bytes(data, size);
  const DecodeStatus s = decoder.decode(f, m);
  WTIM_FUZZ_REQUIRE(decoder.accepted() + decoder.rejects().total() == 1);
  if (!s.ok()) return 0;
  WTIM_FUZZ_REQUIRE(!f.error && !f.remote && !f.fd && !f.extended && f.len == odrive::kPayloadBytes);
  WTIM_FUZZ_REQUIRE(m.node_id <= odrive::kMaxNodeId);
  const odrive::Limits lim;
  switch (m.command) {
    case odrive::Command::kGetEncoderEstimates:
      WTIM_FUZZ_REQUIRE(std::isfinite(m.encoder.velocity_rev_s) && std::fabs(m.encoder.velocity_rev_s) <= lim.max_abs_velocity_rev_s);
      break;
    case odrive::Command::kGetIq:
      WTIM_FUZZ_REQUIRE(std::isfinite(m.iq.measured_A) && std::fabs(m.iq.measured_A) <= lim.max_abs_current_A);
      break;
    case odrive::Command::kGetBusVoltageCurrent:
      WTIM_FUZZ_REQUIRE(m.bus.voltage_V >= 0.0F && m.bus.voltage_V <= lim.max_bus_voltage_V);
      break;
    case odrive::Command::kGetTorques:
      WTIM_FUZZ_REQUIRE(std::isfinite(m.torques.estimate_Nm) && std::fabs(m.torques.estimate_Nm) <= lim.max_abs_torque_Nm);
      break;
    case odrive::Command::kHeartbeat:
      break;
    case odrive::Command::kSetInputVel:
      broken("a command is never decoded as telemetry", __FILE__, __LINE__, data, size);
  }
  return 0;
}

int cia402(const std::uint8_t* data, std::size_t size) {
  static const cia402::DecoderConfig config = cia402::default_config({10.0, 2.0, 0.10471975511965977, 0.001});
  cia402::Decoder decoder(config);
  cia402::Sample s;
  const CanFrame f = frame_from_bytes(data, size);
  if (!decoder.decode(f, s).ok()) return 0;
  WTIM_FUZZ_REQUIRE(s.node_id >= 1 && s.node_id <= cia402::kMaxNodeId);
  WTIM_FUZZ_REQUIRE(std::isfinite(s.motor_velocity_rad_s) && std::isfinite(s.motor_current_A) && std::isfinite(s.motor_torque_Nm));
  WTIM_FUZZ_REQUIRE(std::fabs(s.motor_velocity_rad_s) <= config.limits.max_abs_velocity_rad_s);
  WTIM_FUZZ_REQUIRE(std::fabs(s.motor_current_A) <= config.limits.max_abs_per_mille / 1000.0 * config.scaling.rated_current_A);
  return 0;
}

int candump_line(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  CandumpRecord r;
  if (parse_candump_line(line, r) != LogLineError::kNone) return 0;
  WTIM_FUZZ_REQUIRE(is_well_formed(r.frame));
  // What we read we can write, and what we write reads back the same.
  char buf[kMaxCandumpLineBytes];
  const std::size_t n = format_candump_line(r.frame, r.interface(), buf, sizeof(buf));
  WTIM_FUZZ_REQUIRE(n > 0);
  CandumpRecord again;
  WTIM_FUZZ_REQUIRE(parse_candump_line(std::string_view(buf, n), again) == LogLineError::kNone);
  WTIM_FUZZ_REQUIRE(same_frame(r.frame, again.frame) && r.frame.timestamp_ns == again.frame.timestamp_ns);
  WTIM_FUZZ_REQUIRE(r.interface() == again.interface());
  return 0;
}

int raw_frame(const std::uint8_t* data, std::size_t size) {
  CanFrame f;
  if (frame_from_raw(data, size, f) != RawFrameStatus::kOk) return 0;
  WTIM_FUZZ_REQUIRE(is_well_formed(f));
  std::uint8_t bytes[kMaxRawFrameBytes];
  std::size_t n = 0;
  WTIM_FUZZ_REQUIRE(frame_to_raw(f, bytes, n) == RawFrameStatus::kOk && n == size);
  CanFrame back;
  WTIM_FUZZ_REQUIRE(frame_from_raw(bytes, n, back) == RawFrameStatus::kOk && same_frame(f, back));
  return 0;
}

}  // namespace wtim::fuzz
