// The messages an ODrive sends on its own, at configured rates, and their
// fixed per-wheel schedule.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/plant/plant_config.h"

namespace wtim::plant {

/// In the order they go out when due at the same instant.
enum class Cyclic : std::uint8_t { kHeartbeat = 0, kEncoder, kIq, kTorques, kBusVoltage, kCount };
constexpr std::size_t kNumCyclic = static_cast<std::size_t>(Cyclic::kCount);

constexpr drivers::odrive::Command command_of(Cyclic m) {
  switch (m) {
    case Cyclic::kHeartbeat:
      return drivers::odrive::Command::kHeartbeat;
    case Cyclic::kEncoder:
      return drivers::odrive::Command::kGetEncoderEstimates;
    case Cyclic::kIq:
      return drivers::odrive::Command::kGetIq;
    case Cyclic::kTorques:
      return drivers::odrive::Command::kGetTorques;
    case Cyclic::kBusVoltage:
      return drivers::odrive::Command::kGetBusVoltageCurrent;
    case Cyclic::kCount:
      break;
  }
  return drivers::odrive::Command::kHeartbeat;
}

double rate_hz(const MessageRates& rates, Cyclic m);

/// The due times of one wheel's cyclic messages: start + offset + k / rate.
/// Counting ticks, rather than adding periods, keeps a long run free of drift.
/// Wheel w of n starts a fraction w / n of each period late, so that the
/// wheels' frames interleave on the bus as unsynchronised controllers do.
class CyclicSchedule {
 public:
  void start(const MessageRates& rates, double start_s, std::size_t wheel, std::size_t num_wheels);
  /// [s] when message `m` is next due; +inf if it is not cyclic.
  double due_s(Cyclic m) const;
  void advance(Cyclic m) { ++ticks_[static_cast<std::size_t>(m)]; }

 private:
  std::array<double, kNumCyclic> period_s_{};
  std::array<double, kNumCyclic> offset_s_{};
  std::array<std::int64_t, kNumCyclic> ticks_{};
  double start_s_ = 0.0;
};

}  // namespace wtim::plant
