// `wtim-node --sim`: the simulated plant of plant/ on its own thread,
// talking ODrive CAN Simple to the node over an in-process socketpair that
// carries real `struct can_frame` bytes, so the node's whole CAN path runs
// unchanged.  The plant's non-CAN inputs (ground speed, drawbar pull,
// sinkage) reach the estimation thread through a bounded queue, as they
// would over LCM.  A node::CanSource: the node itself links no plant.
// Its config is the node config's [sim] table (sim_settings.h).
#pragma once

#include <atomic>
#include <iosfwd>
#include <memory>
#include <string>
#include <thread>

#include <boost/lockfree/spsc_queue.hpp>

#include "wtim/drivers/fd_transport.hpp"
#include "wtim/node/can_source.h"
#include "wtim/node/node_config.h"
#include "wtim/node/robot_inputs.h"
#include "wtim/plant/wheel_plant.h"
#include "wtim/sim/sim_settings.h"

namespace wtim::sim {

using node::NodeConfig;
using node::RobotInputs;

class SimCanSource : public node::CanSource {
 public:
  static constexpr double kInputRate_hz = 50.0;  ///< ground speed etc., as a robot's odometry would
  static constexpr std::size_t kInputCapacity = 256;

  /// Loads the plant of `sim` and connects the socketpair.
  bool init(const SimSettings& sim, std::string* error);
  ~SimCanSource() override { stop(); }
  /// The node's end of the in-process bus.
  drivers::FdTransport& transport() override { return *node_end_; }
  void start() override;
  void stop() override;
  /// Lifted mode (drivetrain calibration): before start().
  bool lift_wheels() override {
    plant_.set_lifted(true);
    return true;
  }
  /// The estimation thread's side: every plant input since the last call.
  void poll_inputs(RobotInputs* inputs) override;
  std::uint64_t input_overflows() const { return input_overflows_.load(); }

 private:
  void run();

  plant::PlantConfig plant_config_;
  bool ground_speed_from_plant_ = true;
  plant::WheelPlant plant_;
  std::unique_ptr<drivers::FdTransport> node_end_;
  std::unique_ptr<drivers::FdTransport> plant_end_;
  boost::lockfree::spsc_queue<plant::RobotInputs, boost::lockfree::capacity<kInputCapacity>> inputs_;
  std::atomic<std::uint64_t> input_overflows_{0};
  std::atomic<bool> running_{false};
  std::thread thread_;
};

/// Feeds every input of `in` (the ground speed unless `with_ground_speed` is
/// false, per-wheel drawbar and sinkage where the plant has those sensors)
/// into `inputs`.
void feed(const plant::RobotInputs& in, const plant::PlantConfig& config, bool with_ground_speed, RobotInputs* inputs);

/// `--sim`: the source of the [sim] plant of the node config file at
/// `config_path`, or nullptr with the reason on `err`.
std::unique_ptr<node::CanSource> open_sim(const std::string& config_path, std::ostream& err);

}  // namespace wtim::sim
