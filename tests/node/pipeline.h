// The node's whole path in one thread, without sockets or LCM: the plant's
// frames through the CAN front end, its inputs into the robot inputs, the
// estimation loop publishing into a recorder.  Deterministic (the plant's
// time is simulated), so exact accounting and convergence can be asserted.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "node_test_support.h"
#include "wtim/node/can_front_end.h"
#include "wtim/node/estimation_loop.h"
#include "wtim/sim/sim_can_source.h"
#include "wtim/plant/wheel_plant.h"

namespace wtim::node::test {

constexpr double kStep_s = 0.001;
constexpr double kInputPeriod_s = 0.02;
constexpr double kStart_s = 1.7e9;  ///< a Unix time, like the real clock

struct Recorder : MessageSink {
  std::vector<wheel_state_t> wheel_states;
  std::vector<soil_estimate_t> estimates;
  std::vector<traction_ff_t> feed_forwards;
  std::vector<health_t> healths;
  void publish(const wheel_state_t& m) override { wheel_states.push_back(m); }
  void publish(const soil_estimate_t& m) override { estimates.push_back(m); }
  void publish(const traction_ff_t& m) override { feed_forwards.push_back(m); }
  void publish(const health_t& m) override { healths.push_back(m); }
};

struct FrameList : plant::FrameSink {
  std::vector<drivers::CanFrame> frames;
  void send(const drivers::CanFrame& f) override { frames.push_back(f); }
};

/// Runs the plant of `config`'s [sim] for `duration_s` into a loop.
struct Pipeline {
  NodeConfig config;
  plant::PlantConfig plant_config;
  plant::WheelPlant plant;
  Recorder out;
  EstimationLoop loop;
  std::unique_ptr<CanFrontEnd> front_end;

  /// `plant_path`: the plant's config; by default the [sim] plant of
  /// data/node/sim.toml (the built-in rover).
  explicit Pipeline(NodeConfig c, bool noise, const std::string& plant_path = sim_plant_path())
      : config(std::move(c)) {
    plant_config = plant::load_plant_config(plant_path);
    if (!noise) plant_config.noise = plant::SensorNoise{};
    std::string error;
    EXPECT_TRUE(plant.init(plant_config, &error)) << error;
    EXPECT_TRUE(loop.init(config, &out, &error)) << error;
    front_end = std::make_unique<CanFrontEnd>(config);
  }

  /// Continues the run by `duration_s` of simulated time.
  void run(double duration_s) {
    FrameList frames;
    drivers::WheelMeasurement m;
    const int steps = static_cast<int>(std::lround(duration_s / kStep_s));
    const int input_every = static_cast<int>(std::lround(kInputPeriod_s / kStep_s));
    for (int i = 0; i < steps; ++i, ++step_) {
      const double t = now_s();
      frames.frames.clear();
      plant.step(t, frames);
      for (const drivers::CanFrame& f : frames.frames) {
        if (lose && lose(f)) continue;
        if (front_end->handle(f, m)) loop.on_measurement(m);
      }
      if (step_ % input_every == 0) sim::feed(plant.inputs(), plant_config, true, &loop.inputs());
      loop.tick(t, front_end->stats());
    }
  }
  double now_s() const { return kStart_s + static_cast<double>(step_) * kStep_s; }
  /// The bus: when set, frames it returns true for never reach the node.
  std::function<bool(const drivers::CanFrame&)> lose;
  long step_ = 0;
};

}  // namespace wtim::node::test
