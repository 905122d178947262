// The frames on the bus: what the node decodes is the truth, at the
// configured rates, in time order, and reproducible from the seed.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <map>

#include "plant_fixture.h"
#include "wtim/drivers/little_endian.hpp"

namespace wtim::plant {
namespace {

namespace odrive = drivers::odrive;
using test::kStartTime_s;

/// Frames carry float32: the decoded wheel quantities are the truth to a few
/// float32 roundings (the value, then the drivetrain's products).
constexpr double kFloat32RelTol = 4.0 * FLT_EPSILON;
constexpr double kTimestampTol_s = 1e-6;  // double Unix seconds to integer ns

/// Decodes every frame as the node does and compares each completed sample
/// with the plant's truth at that instant (the sink is called while the
/// plant's truth is at the frame's time).
struct CheckingSink : FrameSink {
  const WheelPlant* plant = nullptr;
  odrive::Decoder decoder;
  drivers::WheelAssembler assembler;
  int samples = 0;
  CheckingSink(const WheelPlant& p, const drivers::WheelConfig& w) : plant(&p), assembler(w) {}

  void send(const drivers::CanFrame& frame) override {
    odrive::Message message;
    ASSERT_TRUE(decoder.decode(frame, message).ok());
    drivers::WheelMeasurement m;
    if (!assembler.update(message, m)) return;
    ++samples;
    const WheelTruth& t = plant->truth(m.wheel_index);
    EXPECT_NEAR(m.time_s, t.time_s, kTimestampTol_s);
    EXPECT_NEAR(m.wheel_speed_rad_s, t.wheel_speed_rad_s, kFloat32RelTol * std::abs(t.wheel_speed_rad_s));
    EXPECT_NEAR(m.wheel_torque_Nm, t.wheel_torque_Nm, kFloat32RelTol * std::abs(t.wheel_torque_Nm));
  }
};

TEST(WheelPlant, DecodedFramesAreTheTruth) {
  const PlantConfig c = test::noiseless("sim_fjs1_4wd.toml");
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  CheckingSink sink(plant, wheel_config(c));
  test::run(plant, sink, 0.0, 3.0, 0.01);
  EXPECT_EQ(sink.samples, static_cast<int>(plant.counters().cyclic[static_cast<std::size_t>(Cyclic::kIq)]));
  EXPECT_GT(sink.samples, 4 * 290);
  EXPECT_EQ(sink.decoder.rejects().total(), 0u);
  EXPECT_EQ(plant.counters().truth_failures, 0u);
  // The torque is the soil's plus the truth's drivetrain friction.
  const WheelTruth& t = plant.truth(0);
  EXPECT_GT(t.wheel_torque_Nm, t.soil_torque_Nm);
}

TEST(WheelPlant, FrameCountsFollowTheRatesInTimeOrder) {
  PlantConfig c = test::noiseless("sim_fjs1_4wd.toml");
  c.rates.torques_hz = 50.0;
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  test::RecordingSink sink;
  const double duration_s = 10.0;
  // Steps at an odd interval, unrelated to the message periods.
  double previous_s = kStartTime_s;
  std::size_t seen = 0;
  for (double t = 0.0; t <= duration_s; t += 0.0137) {
    plant.step(kStartTime_s + t, sink);
    for (; seen < sink.frames.size(); ++seen) {
      const double stamp_s = sink.frames[seen].time_s();
      EXPECT_GE(stamp_s, previous_s - kTimestampTol_s);  // time order across wheels and messages
      EXPECT_LE(stamp_s, kStartTime_s + t + kTimestampTol_s);
      previous_s = stamp_s;
    }
  }
  const double last_s = plant.truth(0).time_s - kStartTime_s;
  std::map<std::uint32_t, int> per_id;
  for (const drivers::CanFrame& f : sink.frames) ++per_id[f.id];
  const std::pair<odrive::Command, double> rates[] = {{odrive::Command::kGetEncoderEstimates, c.rates.encoder_hz},
                                                      {odrive::Command::kGetIq, c.rates.iq_hz},
                                                      {odrive::Command::kHeartbeat, c.rates.heartbeat_hz},
                                                      {odrive::Command::kGetTorques, c.rates.torques_hz},
                                                      {odrive::Command::kGetBusVoltageCurrent, 0.0}};
  for (const PlantWheel& w : c.wheels) {
    for (const auto& [command, hz] : rates) {
      // Ticks at offset + k / rate in [0, last]: rate * last, give or take one.
      const int count = per_id[odrive::arbitration_id(w.node_id, command)];
      EXPECT_NEAR(count, hz * last_s, 1.0) << int(w.node_id) << " cmd " << int(command);
    }
  }
  EXPECT_EQ(sink.frames.size(), plant.counters().frames_sent);
}

TEST(WheelPlant, HeartbeatSaysClosedLoopWithoutError) {
  const PlantConfig c = test::noiseless("sim_fjs1.toml");
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  test::RecordingSink sink;
  test::run(plant, sink, 0.0, 1.0, 0.01);
  odrive::Decoder decoder;
  int heartbeats = 0;
  for (const drivers::CanFrame& f : sink.frames) {
    odrive::Message m;
    ASSERT_TRUE(decoder.decode(f, m).ok());
    if (m.command != odrive::Command::kHeartbeat) continue;
    ++heartbeats;
    EXPECT_EQ(m.heartbeat.axis_state, kAxisStateClosedLoop);
    EXPECT_EQ(m.heartbeat.axis_error, 0u);
  }
  EXPECT_EQ(heartbeats, 11);  // 0, 0.1, ..., 1.0 s
}

TEST(WheelPlant, EveryRequestGetsExactlyOneReplyOfItsCommand) {
  PlantConfig c = test::noiseless("sim_fjs1_4wd.toml");
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  test::RecordingSink cyclic;
  test::run(plant, cyclic, 0.0, 0.5, 0.01);
  const double ask_s = kStartTime_s + 0.5023;
  for (const PlantWheel& w : c.wheels) {
    for (const odrive::Command command :
         {odrive::Command::kHeartbeat, odrive::Command::kGetEncoderEstimates, odrive::Command::kGetIq,
          odrive::Command::kGetTorques, odrive::Command::kGetBusVoltageCurrent}) {
      test::RecordingSink replies;
      plant.on_frame(odrive::encode_request(w.node_id, command), ask_s, replies);
      ASSERT_EQ(replies.frames.size(), 1u);
      const drivers::CanFrame& r = replies.frames[0];
      EXPECT_EQ(r.id, odrive::arbitration_id(w.node_id, command));
      EXPECT_FALSE(r.remote);
      EXPECT_EQ(r.len, odrive::kPayloadBytes);
      EXPECT_NEAR(r.time_s(), ask_s, kTimestampTol_s);
      odrive::Decoder decoder;
      odrive::Message m;
      EXPECT_TRUE(decoder.decode(r, m).ok());
    }
  }
  EXPECT_EQ(plant.counters().rtr_replies, 4u * 5u);
  // Requests nobody serves: a command that is not telemetry, a node that is not ours.
  test::RecordingSink none;
  plant.on_frame(odrive::encode_request(c.wheels[0].node_id, odrive::Command::kSetInputVel), ask_s, none);
  plant.on_frame(odrive::encode_request(40, odrive::Command::kGetIq), ask_s, none);
  EXPECT_TRUE(none.frames.empty());
  EXPECT_EQ(plant.counters().rtr_unanswered, 1u);
  EXPECT_EQ(plant.counters().foreign_frames, 1u);
}

TEST(WheelPlant, RequestedEncoderEstimateIsTheCurrentTruth) {
  const PlantConfig c = test::noiseless("sim_fjs1.toml");
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  test::RecordingSink sink;
  test::run(plant, sink, 0.0, 0.3, 0.01);
  test::RecordingSink reply;
  plant.on_frame(odrive::encode_request(1, odrive::Command::kGetEncoderEstimates), kStartTime_s + 0.3, reply);
  ASSERT_EQ(reply.frames.size(), 1u);
  const float velocity = drivers::load_f32_le(&reply.frames[0].data[4]);
  EXPECT_FLOAT_EQ(velocity, static_cast<float>(rev_per_s(plant.truth(0).motor_speed_rad_s)));
}

std::vector<drivers::CanFrame> record(const PlantConfig& c, double seconds) {
  WheelPlant plant;
  std::string error;
  EXPECT_TRUE(plant.init(c, &error)) << error;
  test::RecordingSink sink;
  test::run(plant, sink, 0.0, seconds, 0.01);
  return sink.frames;
}

bool same_bytes(const drivers::CanFrame& a, const drivers::CanFrame& b) {
  return a.id == b.id && a.len == b.len && a.data == b.data && a.timestamp_ns == b.timestamp_ns;
}

TEST(WheelPlant, SameSeedSameBytesOtherSeedOtherNoise) {
  PlantConfig c = load_plant_config(test::plant_data("sim_fjs1_4wd.toml"));
  const std::vector<drivers::CanFrame> a = record(c, 2.0);
  const std::vector<drivers::CanFrame> b = record(c, 2.0);
  c.seed += 1;
  const std::vector<drivers::CanFrame> other = record(c, 2.0);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), other.size());
  std::size_t differing = 0, noisy = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_bytes(a[i], b[i])) << i;
    EXPECT_EQ(a[i].id, other[i].id);
    EXPECT_EQ(a[i].timestamp_ns, other[i].timestamp_ns);
    const auto command = static_cast<odrive::Command>(odrive::command_of(a[i].id));
    if (command == odrive::Command::kGetEncoderEstimates || command == odrive::Command::kGetIq) {
      ++noisy;
      differing += same_bytes(a[i], other[i]) ? 0 : 1;
    }
  }
  EXPECT_EQ(differing, noisy);  // every noisy frame differs with another seed
  // Without noise the seed does not matter.
  c.noise = SensorNoise{};
  const std::vector<drivers::CanFrame> quiet_a = record(c, 0.5);
  c.seed += 1;
  const std::vector<drivers::CanFrame> quiet_b = record(c, 0.5);
  for (std::size_t i = 0; i < quiet_a.size(); ++i) EXPECT_TRUE(same_bytes(quiet_a[i], quiet_b[i])) << i;
}

TEST(WheelPlant, NoiseHasTheConfiguredSigma) {
  PlantConfig c = test::noiseless("sim_fjs1.toml");
  c.noise.velocity_rev_s = 0.05;
  c.noise.current_A = 0.2;
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  // Decode the noisy values against the truth at each frame.
  struct NoiseSink : FrameSink {
    const WheelPlant* plant;
    double sum_v2 = 0, sum_i2 = 0, sum_v = 0, sum_i = 0;
    int n_v = 0, n_i = 0;
    void send(const drivers::CanFrame& f) override {
      const WheelTruth& t = plant->truth(0);
      const double second = drivers::load_f32_le(&f.data[4]);
      if (odrive::command_of(f.id) == static_cast<std::uint8_t>(odrive::Command::kGetEncoderEstimates)) {
        const double e = second - rev_per_s(t.motor_speed_rad_s);
        sum_v += e, sum_v2 += e * e, ++n_v;
      } else if (odrive::command_of(f.id) == static_cast<std::uint8_t>(odrive::Command::kGetIq)) {
        const double e = second - t.motor_current_A;
        sum_i += e, sum_i2 += e * e, ++n_i;
      }
    }
  } sink;
  sink.plant = &plant;
  test::run(plant, sink, 0.0, 40.0, 0.01);
  ASSERT_GT(sink.n_v, 3000);
  // A sample standard deviation of n Gaussians has a relative sigma 1/sqrt(2n):
  // 5 of those is a bound a correct plant fails once in millions of seeds.
  const double rel_bound = 5.0 / std::sqrt(2.0 * sink.n_v);
  EXPECT_NEAR(std::sqrt(sink.sum_v2 / sink.n_v) / c.noise.velocity_rev_s, 1.0, rel_bound);
  EXPECT_NEAR(std::sqrt(sink.sum_i2 / sink.n_i) / c.noise.current_A, 1.0, rel_bound);
  EXPECT_NEAR(sink.sum_v / sink.n_v, 0.0, 5.0 * c.noise.velocity_rev_s / std::sqrt(sink.n_v));
  EXPECT_NEAR(sink.sum_i / sink.n_i, 0.0, 5.0 * c.noise.current_A / std::sqrt(sink.n_i));
}

TEST(WheelPlant, TimeGoingBackIsCountedAndIgnored) {
  const PlantConfig c = test::noiseless("sim_fjs1.toml");
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  test::RecordingSink sink;
  plant.step(kStartTime_s + 1.0, sink);
  const std::size_t sent = sink.frames.size();
  plant.step(kStartTime_s + 0.5, sink);
  plant.step(std::nan(""), sink);
  EXPECT_EQ(sink.frames.size(), sent);
  EXPECT_EQ(plant.counters().rejected_calls, 2u);
}

// A held contact (plant.contact_period_s) differs from the exact one by no
// more than the exact torque moves in one period, and is solved again only
// once per period.
TEST(WheelPlant, AHeldContactStaysCloseToTheExactOne) {
  PlantConfig exact_config = test::noiseless("sim_fjs1.toml");
  PlantConfig held_config = exact_config;
  held_config.contact_period_s = 0.02;
  WheelPlant exact, held;
  std::string error;
  ASSERT_TRUE(exact.init(exact_config, &error)) << error;
  ASSERT_TRUE(held.init(held_config, &error)) << error;
  test::RecordingSink sink;
  constexpr double kDt_s = 0.001, kRun_s = 5.0;
  double max_diff_Nm = 0.0, max_rate_Nm_s = 0.0, held_changes = 0.0, last_exact_Nm = 0.0, last_held_Nm = 0.0;
  for (int i = 0; i <= static_cast<int>(kRun_s / kDt_s); ++i) {
    const double t = kStartTime_s + i * kDt_s;
    exact.step(t, sink);
    held.step(t, sink);
    const double te = exact.truth(0).soil_torque_Nm, th = held.truth(0).soil_torque_Nm;
    max_diff_Nm = std::max(max_diff_Nm, std::fabs(te - th));
    if (i > 0) {
      max_rate_Nm_s = std::max(max_rate_Nm_s, std::fabs(te - last_exact_Nm) / kDt_s);
      if (th != last_held_Nm) ++held_changes;
    }
    last_exact_Nm = te;
    last_held_Nm = th;
    EXPECT_DOUBLE_EQ(exact.truth(0).slip, held.truth(0).slip) << "the motion itself is never held";
  }
  EXPECT_GT(max_diff_Nm, 0.0) << "the contact was not held";
  EXPECT_LE(max_diff_Nm, max_rate_Nm_s * (held_config.contact_period_s + kDt_s));
  EXPECT_LE(held_changes, kRun_s / held_config.contact_period_s + 1.0);
}

}  // namespace
}  // namespace wtim::plant
