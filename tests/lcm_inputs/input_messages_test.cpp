// The one builder of the node's LCM input messages, for each wheel layout a
// simulator can have: the robot's order, a permuted order (mirrored motors
// wired in another order), a sparse set (a sensor on two wheels of six), and
// an index beyond the message.  Arrays are by the robot's wheel index, and an
// unknown sigma is -1, in every case.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "wtim/lcm_inputs/input_messages.h"
#include "wtim/sim/plant_messages.h"

namespace wtim::lcm_inputs {
namespace {

TEST(InputMessages, WheelsInTheRobotsOrder) {
  const ground_speed_t m = ground_speed_message(7, 0.3, 0.01, 0.0, 0.02,
                                               {{0, 0.30, 0.0, true}, {1, 0.31, 0.0, true}, {2, 0.29, 0.0, true}});
  EXPECT_EQ(m.utime, 7);
  EXPECT_EQ(m.num_wheels, 3);
  EXPECT_EQ(m.source, +ground_speed_t::SOURCE_PER_WHEEL);  // unary +: no ODR-use of the constant
  EXPECT_DOUBLE_EQ(m.wheel_v_x_m_s[1], 0.31);
  EXPECT_DOUBLE_EQ(m.sigma_m_s, 0.02);
}

TEST(InputMessages, APermutedLayoutLandsAtTheRobotsIndices) {
  // The simulator's wheel k is the robot's wheel order[k].
  const std::vector<std::size_t> order = {2, 0, 3, 1};
  std::vector<WheelVelocity> wheels;
  for (std::size_t k = 0; k < order.size(); ++k) wheels.push_back({order[k], 1.0 + k, -1.0 - k, true});
  const ground_speed_t m = ground_speed_message(0, 1.0, 0.0, 0.0, 0.0, wheels);
  EXPECT_EQ(m.num_wheels, 4);
  for (std::size_t k = 0; k < order.size(); ++k) {
    EXPECT_DOUBLE_EQ(m.wheel_v_x_m_s[order[k]], 1.0 + k) << k;
    EXPECT_DOUBLE_EQ(m.wheel_v_y_m_s[order[k]], -1.0 - k) << k;
  }
  EXPECT_DOUBLE_EQ(m.sigma_m_s, kUnknownSigma) << "a sigma of 0 is unknown, not perfect";
}

TEST(InputMessages, ASparseLayoutLeavesTheOtherWheelsInvalid) {
  const ground_speed_t m = ground_speed_message(0, 1.0, 0.0, 0.0, 0.1, {{1, 0.9, 0.0, true}, {5, 1.1, 0.0, true}});
  EXPECT_EQ(m.num_wheels, 6);
  for (int w : {0, 2, 3, 4}) EXPECT_FALSE(m.wheel_valid[w]) << w;
  EXPECT_TRUE(m.wheel_valid[1] && m.wheel_valid[5]);
  const wheel_load_t l = wheel_load_message(0, {{4, 120.0, 0.0, true}});
  EXPECT_EQ(l.num_wheels, 5);
  EXPECT_DOUBLE_EQ(l.normal_load_N[4], 120.0);
  EXPECT_DOUBLE_EQ(l.sigma_N[4], kUnknownSigma);
}

TEST(InputMessages, AWheelBeyondTheMessageIsRefusedNotWrittenPast) {
  EXPECT_THROW(ground_speed_message(0, 0, 0, 0, 0, {{8, 0.0, 0.0, true}}), std::invalid_argument);
  EXPECT_THROW(wheel_load_message(0, {{8, 1.0, 1.0, true}}), std::invalid_argument);
}

TEST(InputMessages, PerWheelSensorsCarryTheirIndexAndSigma) {
  const drawbar_t d = drawbar_message(5, 3, 12.0, -1.5, 0.4);
  EXPECT_EQ(d.wheel_index, 3);
  EXPECT_DOUBLE_EQ(d.sigma_N, 0.4);
  const sinkage_t s = sinkage_message(5, 2, 0.02, -3.0);
  EXPECT_EQ(s.wheel_index, 2);
  EXPECT_DOUBLE_EQ(s.sigma_m, kUnknownSigma);
  EXPECT_EQ(s_to_utime(1.0000004), 1000000);
  EXPECT_EQ(s_to_utime(1.0000006), 1000001);
}

// The plant's readings: its wheel i is the robot's config.wheels[i].wheel_index.
TEST(PlantMessages, ThePlantsWheelOrderMapsToTheRobotsIndices) {
  plant::PlantConfig config;
  config.wheels.resize(2);
  config.wheels[0].wheel_index = 3;  // the plant keeps the rear-left first
  config.wheels[1].wheel_index = 0;
  plant::RobotInputs in;
  in.time_s = 2.5;
  in.num_wheels = 2;
  in.speed_sigma_m_s = 0.01;
  in.wheels[0] = {0.4, 0.0, 5.0, 0.1, 0.03, 60.0, true, true, true};
  in.wheels[1] = {0.6, 0.0, 0.0, 0.0, 0.0, 60.0, true, false, false};
  const sim::PlantMessages m = sim::plant_messages(in, config);
  EXPECT_EQ(m.ground_speed.utime, 2500000);
  EXPECT_EQ(m.ground_speed.num_wheels, 4);
  EXPECT_DOUBLE_EQ(m.ground_speed.wheel_v_x_m_s[3], 0.4);
  EXPECT_DOUBLE_EQ(m.ground_speed.wheel_v_x_m_s[0], 0.6);
  ASSERT_EQ(m.drawbar.size(), 1u);
  EXPECT_EQ(m.drawbar[0].wheel_index, 3);
  EXPECT_DOUBLE_EQ(m.drawbar[0].sigma_N, kUnknownSigma);
  ASSERT_EQ(m.sinkage.size(), 1u);
  EXPECT_EQ(m.sinkage[0].wheel_index, 3);
}

}  // namespace
}  // namespace wtim::lcm_inputs
