// --calibrate-drivetrain on a robot (not a simulator): nothing moves without
// a "yes", and however the sweep ends, every drive is told zero velocity,
// then idle.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <sstream>

#include "node_test_support.h"
#include "wtim/drivers/little_endian.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/node/can_source.h"
#include "wtim/node/drivetrain_calibration.h"

namespace wtim::node {
namespace {

/// The node's end of an in-process bus; the test holds the drives' end.
class RobotBus : public CanSource {
 public:
  RobotBus() {
    drivers::UniqueFd a, b;
    int err = 0;
    EXPECT_TRUE(drivers::make_seqpacket_pair(a, b, err)) << err;
    node_ = std::make_unique<drivers::FdTransport>(std::move(a));
    drives_ = std::make_unique<drivers::FdTransport>(std::move(b));
  }
  drivers::FdTransport& transport() override { return *node_; }
  bool lift_wheels() override { return false; }  // a robot: the user lifts them
  std::vector<drivers::CanFrame> sent() {
    std::vector<drivers::CanFrame> out;
    drivers::CanFrame f;
    while (drives_->wait_readable(50)) {
      while (drives_->read(f).status == drivers::ReadStatus::kFrame) out.push_back(f);
    }
    return out;
  }

 private:
  std::unique_ptr<drivers::FdTransport> node_, drives_;
};

TEST(CalibrationSafety, WithoutYesNothingIsSent) {
  const NodeConfig c = test::sim_config();
  RobotBus bus;
  std::istringstream in("no\n");
  std::ostringstream out, err;
  EXPECT_EQ(run_calibration(c, CalibrationOptions{}, bus, in, out, err), 1);
  EXPECT_NE(err.str().find("SPIN EVERY WHEEL"), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("not confirmed"), std::string::npos) << err.str();
  EXPECT_TRUE(bus.sent().empty());
}

TEST(CalibrationSafety, AStopLeavesEveryDriveAtZeroAndIdle) {
  const NodeConfig c = test::sim_config();
  RobotBus bus;
  std::atomic<bool> stop{true};  // SIGINT before the first speed
  CalibrationOptions o;
  o.confirmed = true;
  o.stop = &stop;
  std::istringstream in;
  std::ostringstream out, err;
  EXPECT_EQ(run_calibration(c, o, bus, in, out, err), 1);
  EXPECT_NE(err.str().find("commanded 0 and idle"), std::string::npos) << err.str();
  std::set<int> zero, idle;
  for (const drivers::CanFrame& f : bus.sent()) {
    const int node = static_cast<int>(f.id >> 5), cmd = static_cast<int>(f.id & 0x1F);
    if (cmd == static_cast<int>(drivers::odrive::Command::kSetInputVel)) {
      EXPECT_EQ(drivers::load_f32_le(&f.data[0]), 0.0F) << "node " << node << ": only zero velocity after a stop";
      zero.insert(node);
    }
    if (cmd == drivers::odrive::kSetAxisStateCommand) {
      EXPECT_EQ(drivers::load_u32_le(&f.data[0]), drivers::odrive::kAxisStateIdle);
      idle.insert(node);
    }
  }
  for (std::size_t w = 0; w < c.wheels.num_wheels; ++w) {
    EXPECT_EQ(zero.count(c.wheels.wheels[w].node_id), 1u) << "wheel " << w;
    EXPECT_EQ(idle.count(c.wheels.wheels[w].node_id), 1u) << "wheel " << w;
  }
}

TEST(CalibrationSafety, AMirroredMotorIsCommandedSoThatItsWheelTurnsForward) {
  const NodeConfig c = test::config_from_text(test::mirrored_mixed_node_text());
  RobotBus bus;
  CalibrationOptions o;
  o.wheel_speeds_rad_s = {2.0};
  o.settle_s = o.measure_s = 0.01;  // no drive answers here: only the commands are looked at
  o.confirmed = true;
  std::istringstream in;
  std::ostringstream out, err;
  run_calibration(c, o, bus, in, out, err);
  std::set<int> checked;
  for (const drivers::CanFrame& f : bus.sent()) {
    const int node = static_cast<int>(f.id >> 5), cmd = static_cast<int>(f.id & 0x1F);
    const float rev_s = drivers::load_f32_le(&f.data[0]);
    if (cmd != static_cast<int>(drivers::odrive::Command::kSetInputVel) || rev_s == 0.0F || checked.count(node)) continue;
    checked.insert(node);
    for (std::size_t w = 0; w < c.wheels.num_wheels; ++w) {
      const drivers::WheelChannel& wheel = c.wheels.wheels[w];
      if (wheel.node_id != node) continue;
      EXPECT_FLOAT_EQ(rev_s, static_cast<float>(wheel.direction * 2.0 * wheel.drivetrain.gear_ratio / drivers::kTwoPi))
          << "wheel " << w << ", direction " << int(wheel.direction);
    }
  }
  EXPECT_EQ(checked.size(), c.wheels.num_wheels);
}

}  // namespace
}  // namespace wtim::node
