#include "fuzz_targets.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "wtim/drivers/candump_log.hpp"
#include "wtim/drivers/cia402_tpdo.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/drivers/raw_frame.hpp"

namespace wtim::drivers::fuzz {

namespace {

// Prints the broken promise and the input (hex), so that a failure in the
// replay test can be turned into a kept regression file, then aborts.
[[noreturn]] void broken(const char* promise, int line, const std::uint8_t* data, std::size_t size) {
  std::fprintf(stderr, "fuzz_targets.cpp:%d: broken promise: %s\ninput (%zu bytes):", line, promise, size);
  for (std::size_t i = 0; i < size; ++i) std::fprintf(stderr, " %02x", data[i]);
  std::fprintf(stderr, "\n");
  std::abort();
}

#define WTIM_REQUIRE(promise)                                 \
  do {                                                        \
    if (!(promise)) broken(#promise, __LINE__, data, size);   \
  } while (false)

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
  WTIM_REQUIRE(decoder.accepted() + decoder.rejects().total() == 1);
  if (!s.ok()) return 0;
  WTIM_REQUIRE(!f.error && !f.remote && !f.fd && !f.extended && f.len == odrive::kPayloadBytes);
  WTIM_REQUIRE(m.node_id <= odrive::kMaxNodeId);
  const odrive::Limits lim;
  switch (m.command) {
    case odrive::Command::kGetEncoderEstimates:
      WTIM_REQUIRE(std::isfinite(m.encoder.velocity_rev_s) && std::fabs(m.encoder.velocity_rev_s) <= lim.max_abs_velocity_rev_s);
      break;
    case odrive::Command::kGetIq:
      WTIM_REQUIRE(std::isfinite(m.iq.measured_A) && std::fabs(m.iq.measured_A) <= lim.max_abs_current_A);
      break;
    case odrive::Command::kGetBusVoltageCurrent:
      WTIM_REQUIRE(m.bus.voltage_V >= 0.0F && m.bus.voltage_V <= lim.max_bus_voltage_V);
      break;
    case odrive::Command::kGetTorques:
      WTIM_REQUIRE(std::isfinite(m.torques.estimate_Nm) && std::fabs(m.torques.estimate_Nm) <= lim.max_abs_torque_Nm);
      break;
    case odrive::Command::kHeartbeat:
      break;
    case odrive::Command::kSetInputVel:
      broken("a command is never decoded as telemetry", __LINE__, data, size);  // is never decoded as telemetry
  }
  return 0;
}

int cia402(const std::uint8_t* data, std::size_t size) {
  static const cia402::DecoderConfig config = cia402::default_config({10.0, 2.0, 0.10471975511965977, 0.001});
  cia402::Decoder decoder(config);
  cia402::Sample s;
  const CanFrame f = frame_from_bytes(data, size);
  if (!decoder.decode(f, s).ok()) return 0;
  WTIM_REQUIRE(s.node_id >= 1 && s.node_id <= cia402::kMaxNodeId);
  WTIM_REQUIRE(std::isfinite(s.motor_velocity_rad_s) && std::isfinite(s.motor_current_A) && std::isfinite(s.motor_torque_Nm));
  WTIM_REQUIRE(std::fabs(s.motor_velocity_rad_s) <= config.limits.max_abs_velocity_rad_s);
  WTIM_REQUIRE(std::fabs(s.motor_current_A) <= config.limits.max_abs_per_mille / 1000.0 * config.scaling.rated_current_A);
  return 0;
}

int candump_line(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  CandumpRecord r;
  if (parse_candump_line(line, r) != LogLineError::kNone) return 0;
  WTIM_REQUIRE(is_well_formed(r.frame));
  // What we read we can write, and what we write reads back the same.
  char buf[kMaxCandumpLineBytes];
  const std::size_t n = format_candump_line(r.frame, r.interface(), buf, sizeof(buf));
  WTIM_REQUIRE(n > 0);
  CandumpRecord again;
  WTIM_REQUIRE(parse_candump_line(std::string_view(buf, n), again) == LogLineError::kNone);
  WTIM_REQUIRE(same_frame(r.frame, again.frame) && r.frame.timestamp_ns == again.frame.timestamp_ns);
  WTIM_REQUIRE(r.interface() == again.interface());
  return 0;
}

int raw_frame(const std::uint8_t* data, std::size_t size) {
  CanFrame f;
  if (frame_from_raw(data, size, f) != RawFrameStatus::kOk) return 0;
  WTIM_REQUIRE(is_well_formed(f));
  std::uint8_t bytes[kMaxRawFrameBytes];
  std::size_t n = 0;
  WTIM_REQUIRE(frame_to_raw(f, bytes, n) == RawFrameStatus::kOk && n == size);
  CanFrame back;
  WTIM_REQUIRE(frame_from_raw(bytes, n, back) == RawFrameStatus::kOk && same_frame(f, back));
  return 0;
}

}  // namespace wtim::drivers::fuzz
