// `wtim-node --sim`: the simulated plant of plant/ on its own thread,
// talking ODrive CAN Simple to the node over an in-process socketpair that
// carries real `struct can_frame` bytes, so the node's whole CAN path runs
// unchanged.  The plant's non-CAN inputs (ground speed, drawbar pull,
// sinkage) reach the estimation thread through a bounded queue, as they
// would over LCM.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include <boost/lockfree/spsc_queue.hpp>

#include "wtim/drivers/fd_transport.hpp"
#include "wtim/node/node_config.h"
#include "wtim/node/robot_inputs.h"
#include "wtim/plant/wheel_plant.h"

namespace wtim::node {

class SimPlant {
 public:
  static constexpr double kInputRate_hz = 50.0;  ///< ground speed etc., as a robot's odometry would
  static constexpr std::size_t kInputCapacity = 256;

  /// Loads node.sim_plant_path and connects the socketpair.
  bool init(const NodeConfig& node, std::string* error);
  /// The node's end of the in-process bus.
  drivers::FdTransport& node_transport() { return *node_end_; }
  bool start();
  void stop();
  /// Lifted mode (drivetrain calibration): set before start().
  void set_lifted(bool lifted) { plant_.set_lifted(lifted); }
  /// Consumer side (the estimation thread): the newest plant inputs.
  bool pop_inputs(plant::RobotInputs& out) { return inputs_.pop(out); }
  std::uint64_t input_overflows() const { return input_overflows_.load(); }
  const plant::PlantConfig& plant_config() const { return plant_config_; }

 private:
  void run();

  plant::PlantConfig plant_config_;
  plant::WheelPlant plant_;
  std::unique_ptr<drivers::FdTransport> node_end_;
  std::unique_ptr<drivers::FdTransport> plant_end_;
  boost::lockfree::spsc_queue<plant::RobotInputs, boost::lockfree::capacity<kInputCapacity>> inputs_;
  std::atomic<std::uint64_t> input_overflows_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

/// The plant's inputs as the node's LCM input messages, stamped `utime`.
ground_speed_t to_ground_speed(const plant::RobotInputs& in, const plant::PlantConfig& config, std::int64_t utime);
/// Feeds every input of `in` (ground speed, per-wheel drawbar and sinkage
/// where the plant has those sensors) into `inputs`.
void feed(const plant::RobotInputs& in, const plant::PlantConfig& config, RobotInputs* inputs);

}  // namespace wtim::node
