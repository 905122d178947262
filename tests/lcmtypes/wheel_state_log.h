// A small LCM log of wheel states written by liblcm's own writer, as
// lcm-logger writes them: the input of the log-reading tests.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "wtim/wheel_state_t.hpp"

namespace wtim::test {

/// `count` events on WTIM_WHEEL_STATE: event i has utime 1000 + i, wheel i,
/// torque 1.5 i N m.  False if liblcm could not write one.
inline bool write_wheel_state_log(const std::string& path, int count) {
  lcm::LogFile log(path, "w");
  if (!log.good()) return false;
  for (int i = 0; i < count; ++i) {
    wtim::wheel_state_t w{};
    w.utime = 1000 + i;
    w.wheel_index = static_cast<int8_t>(i);
    w.wheel_torque_Nm = 1.5 * i;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(w.getEncodedSize()));
    w.encode(buf.data(), 0, static_cast<int>(buf.size()));
    lcm::LogEvent event;
    event.eventnum = i;
    event.timestamp = w.utime;
    event.channel = "WTIM_WHEEL_STATE";
    event.datalen = static_cast<int32_t>(buf.size());
    event.data = buf.data();
    if (log.writeEvent(&event) != 0) return false;
  }
  return true;
}

}  // namespace wtim::test
