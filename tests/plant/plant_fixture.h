// Shared by the plant's tests: the example configs of data/plant/, and sinks
// that record or decode what the plant sends.
#pragma once

#include <string>
#include <vector>

#include "wtim/plant/drivetrain_inverse.h"
#include "wtim/plant/wheel_plant.h"

namespace wtim::plant::test {

inline std::string plant_data(const std::string& file) { return std::string(WTIM_SOURCE_DIR) + "/data/plant/" + file; }

/// An example config with its noise switched off, so frames carry the truth.
inline PlantConfig noiseless(const std::string& file) {
  PlantConfig c = load_plant_config(plant_data(file));
  c.noise = SensorNoise{};
  return c;
}

/// A Unix-like start time, so that the timestamps are of realistic size.
constexpr double kStartTime_s = 1.7e9;

struct RecordingSink : FrameSink {
  std::vector<drivers::CanFrame> frames;
  void send(const drivers::CanFrame& frame) override { frames.push_back(frame); }
};

/// Steps `plant` from `from_s` to `to_s` (relative to kStartTime_s) every `dt_s`.
inline void run(WheelPlant& plant, FrameSink& sink, double from_s, double to_s, double dt_s) {
  const int steps = static_cast<int>((to_s - from_s) / dt_s + 0.5);
  for (int i = 0; i <= steps; ++i) plant.step(kStartTime_s + from_s + i * dt_s, sink);
}

}  // namespace wtim::plant::test
