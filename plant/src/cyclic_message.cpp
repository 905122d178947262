#include "wtim/plant/cyclic_message.h"

namespace wtim::plant {

double rate_hz(const MessageRates& rates, Cyclic m) {
  switch (m) {
    case Cyclic::kHeartbeat:
      return rates.heartbeat_hz;
    case Cyclic::kEncoder:
      return rates.encoder_hz;
    case Cyclic::kIq:
      return rates.iq_hz;
    case Cyclic::kTorques:
      return rates.torques_hz;
    case Cyclic::kBusVoltage:
      return rates.bus_voltage_hz;
    case Cyclic::kCount:
      break;
  }
  return 0.0;
}

void CyclicSchedule::start(const MessageRates& rates, double start_s, std::size_t wheel, std::size_t num_wheels) {
  start_s_ = start_s;
  for (std::size_t i = 0; i < kNumCyclic; ++i) {
    const double hz = rate_hz(rates, static_cast<Cyclic>(i));
    period_s_[i] = hz > 0.0 ? 1.0 / hz : 0.0;
    offset_s_[i] = period_s_[i] * static_cast<double>(wheel) / static_cast<double>(num_wheels);
    ticks_[i] = 0;
  }
}

double CyclicSchedule::due_s(Cyclic m) const {
  const auto i = static_cast<std::size_t>(m);
  if (period_s_[i] <= 0.0) return std::numeric_limits<double>::infinity();
  return start_s_ + offset_s_[i] + static_cast<double>(ticks_[i]) * period_s_[i];
}

}  // namespace wtim::plant
