// Faults between the plant and the bus, each accounted for by count.
#include <gtest/gtest.h>

#include <cmath>

#include "plant_fixture.h"
#include "wtim/drivers/little_endian.hpp"
#include "wtim/plant/fault_injector.h"

namespace wtim::plant {
namespace {

namespace odrive = drivers::odrive;
using test::kStartTime_s;

/// A bound a binomial count stays within but once in ~10^6 runs: 5 sigma.
constexpr double kBinomialSigmas = 5.0;
constexpr double kTimestampTol_s = 1e-6;

/// An encoder frame of node 1 at `time_s`, its sequence number in the position.
drivers::CanFrame numbered_frame(std::uint32_t sequence, double time_s) {
  drivers::CanFrame f = odrive::encode_encoder_estimates(1, {static_cast<float>(sequence), 1.0F});
  f.timestamp_ns = std::llround(time_s * 1e9);
  return f;
}

std::uint32_t sequence_of(const drivers::CanFrame& f) {
  return static_cast<std::uint32_t>(drivers::load_f32_le(&f.data[0]));
}

/// Sends `n` numbered frames, one per millisecond, polling as it goes.
void send_numbered(FaultInjector& injector, std::uint32_t n) {
  for (std::uint32_t i = 0; i < n; ++i) {
    const double t = kStartTime_s + 1e-3 * i;
    injector.poll(t);
    injector.send(numbered_frame(i, t));
  }
}

TEST(FaultInjector, WithoutFaultsEveryFramePassesUntouched) {
  test::RecordingSink bus;
  FaultInjector injector(FaultConfig{}, bus);
  send_numbered(injector, 1000);
  ASSERT_EQ(bus.frames.size(), 1000u);
  for (std::uint32_t i = 0; i < 1000; ++i) {
    const drivers::CanFrame expected = numbered_frame(i, kStartTime_s + 1e-3 * i);
    EXPECT_EQ(bus.frames[i].data, expected.data);
    EXPECT_EQ(bus.frames[i].timestamp_ns, expected.timestamp_ns);
  }
  EXPECT_EQ(injector.counters().delivered, 1000u);
  EXPECT_TRUE(injector.counters().balanced());
}

TEST(FaultInjector, LossIsWithinBinomialBounds) {
  FaultConfig config;
  config.loss_pct = 20.0;
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  const double n = 20000;
  send_numbered(injector, static_cast<std::uint32_t>(n));
  const double p = config.loss_pct / 100.0;
  const double lost = static_cast<double>(injector.counters().dropped_loss);
  EXPECT_NEAR(lost, n * p, kBinomialSigmas * std::sqrt(n * p * (1.0 - p)));
  EXPECT_EQ(bus.frames.size() + injector.counters().dropped_loss, n);
  EXPECT_TRUE(injector.counters().balanced());
}

TEST(FaultInjector, BurstsLoseRunsOfFrames) {
  FaultConfig config;
  config.burst_pct = 1.0;
  config.burst_frames = 10;
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  send_numbered(injector, 20000);
  const FaultCounters& k = injector.counters();
  ASSERT_GT(k.bursts, 50u);
  // Every gap in the delivered sequence is a whole number of bursts long.
  std::uint32_t expected = 0;
  std::uint64_t missing = 0;
  for (const drivers::CanFrame& f : bus.frames) {
    const std::uint32_t s = sequence_of(f);
    EXPECT_EQ((s - expected) % config.burst_frames, 0u) << s;
    missing += s - expected;
    expected = s + 1;
  }
  EXPECT_EQ(missing + (20000 - expected), k.dropped_burst);
  EXPECT_LE(k.dropped_burst, k.bursts * config.burst_frames);
  EXPECT_GT(k.dropped_burst, (k.bursts - 1) * config.burst_frames);
}

TEST(FaultInjector, DelayAndJitterStayInTheirWindowInTimeOrder) {
  FaultConfig config;
  config.delay_ms = 5.0;
  config.jitter_ms = 3.0;
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  send_numbered(injector, 5000);
  injector.flush();
  ASSERT_EQ(bus.frames.size(), 5000u);
  std::int64_t previous_ns = 0;
  bool reordered = false;
  for (std::size_t i = 0; i < bus.frames.size(); ++i) {
    const drivers::CanFrame& f = bus.frames[i];
    const double sent_s = kStartTime_s + 1e-3 * sequence_of(f);
    const double late_s = f.time_s() - sent_s;
    EXPECT_GE(late_s, config.delay_ms * 1e-3 - kTimestampTol_s);
    EXPECT_LT(late_s, (config.delay_ms + config.jitter_ms) * 1e-3 + kTimestampTol_s);
    EXPECT_GE(f.timestamp_ns, previous_ns);  // the bus sees them in release order
    previous_ns = f.timestamp_ns;
    reordered = reordered || (i > 0 && sequence_of(f) < sequence_of(bus.frames[i - 1]));
  }
  EXPECT_TRUE(reordered) << "jitter above the frame interval reorders frames";
  EXPECT_EQ(injector.counters().delayed, 5000u);
  EXPECT_EQ(injector.counters().pending, 0u);
}

TEST(FaultInjector, StallHoldsEveryFrameUntilItsEnd) {
  FaultConfig config;
  config.stall_at_s = 1.0;
  config.stall_ms = 200.0;
  config.flood_load = 0.1;
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  injector.start(kStartTime_s);
  send_numbered(injector, 2000);
  const double begin_s = kStartTime_s + 1.0, end_s = begin_s + 0.2;
  std::size_t at_end = 0;
  for (const drivers::CanFrame& f : bus.frames) {
    EXPECT_FALSE(f.time_s() > begin_s + kTimestampTol_s && f.time_s() < end_s - kTimestampTol_s) << f.time_s();
    if (std::abs(f.time_s() - end_s) < kTimestampTol_s && f.id != 0x700) ++at_end;
  }
  EXPECT_GE(injector.counters().stalled, 199u);
  EXPECT_GE(at_end, injector.counters().stalled);
  EXPECT_TRUE(injector.counters().balanced());
}

TEST(FaultInjector, FloodTakesItsShareOfTheBitrate) {
  FaultConfig config;
  config.flood_load = 0.9;
  config.bitrate_bps = 500000.0;
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  injector.start(kStartTime_s);
  injector.poll(kStartTime_s + 2.0);
  const double expected = 2.0 * config.flood_load * config.bitrate_bps / kClassicFrameBits;
  EXPECT_NEAR(static_cast<double>(injector.counters().flood), expected, 1.0);
  // The node's decoder (our nodes only) rejects every one as a foreign node.
  odrive::DecoderConfig dc;
  dc.accept_only({1, 2, 3, 4});
  odrive::Decoder decoder(dc);
  for (const drivers::CanFrame& f : bus.frames) {
    odrive::Message m;
    EXPECT_GE(f.id, config.flood_id_min);
    EXPECT_LE(f.id, config.flood_id_max);
    decoder.decode(f, m);
  }
  EXPECT_EQ(decoder.rejects()[drivers::RejectReason::kUnknownNode], bus.frames.size());
}

TEST(FaultInjector, CorruptedPlantFramesAreRejectedForTheirReason) {
  const PlantConfig c = test::noiseless("sim_fjs1_4wd.toml");
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  FaultConfig config;
  config.corrupt_pct = 30.0;
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  test::run(plant, injector, 0.0, 5.0, 0.01);
  const FaultCounters& k = injector.counters();
  odrive::Decoder decoder;
  for (const drivers::CanFrame& f : bus.frames) {
    odrive::Message m;
    decoder.decode(f, m);
  }
  ASSERT_GT(k.corrupted_dlc, 100u);
  ASSERT_GT(k.corrupted_nan, 100u);
  EXPECT_EQ(decoder.rejects()[drivers::RejectReason::kWrongLength], k.corrupted_dlc);
  EXPECT_EQ(decoder.rejects()[drivers::RejectReason::kNotFinite], k.corrupted_nan);
  EXPECT_EQ(decoder.accepted(), k.delivered);
  EXPECT_EQ(k.corrupted, k.corrupted_dlc + k.corrupted_nan);
  EXPECT_EQ(k.received, plant.counters().frames_sent);
}

TEST(FaultInjector, EveryFrameIsDeliveredDroppedCorruptedOrPending) {
  const PlantConfig c = load_plant_config(test::plant_data("sim_fjs1_4wd.toml"));
  WheelPlant plant;
  std::string error;
  ASSERT_TRUE(plant.init(c, &error)) << error;
  FaultConfig config;
  config.loss_pct = 20.0;
  config.burst_pct = 0.5;
  config.delay_ms = 2.0;
  config.jitter_ms = 4.0;
  config.stall_at_s = 1.0;
  config.stall_ms = 200.0;
  config.corrupt_pct = 1.0;
  config.flood_load = 0.9;
  FaultError fe;
  ASSERT_TRUE(validate(config, &fe)) << fe.message();
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  for (int i = 0; i <= 300; ++i) {
    const double t = kStartTime_s + 0.01 * i;
    plant.step(t, injector);
    injector.poll(t);
    ASSERT_TRUE(injector.counters().balanced()) << i;
  }
  injector.flush();
  const FaultCounters& k = injector.counters();
  EXPECT_EQ(k.pending, 0u);
  EXPECT_EQ(k.received, plant.counters().frames_sent);
  EXPECT_EQ(k.received, k.delivered + k.corrupted + k.dropped());
  EXPECT_EQ(bus.frames.size(), k.delivered + k.corrupted + k.flood);
  EXPECT_EQ(k.dropped_overflow, 0u);
}

TEST(FaultInjector, OverflowIsCountedNotSilent) {
  FaultConfig config;
  config.delay_ms = 1000.0;
  config.max_pending = 10;
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  send_numbered(injector, 100);
  EXPECT_EQ(injector.counters().pending, 10u);
  EXPECT_EQ(injector.counters().dropped_overflow, 90u);
  EXPECT_TRUE(injector.counters().balanced());
}

/// Frames send_numbered() sends in [from, until): one per ms.  The frame on
/// either edge may fall on one side or the other of it (stamps are rounded to ns).
double frames_in(double from_s, double until_s) { return (until_s - from_s) * 1e3; }
constexpr double kEdgeFrames = 1.0;

TEST(FaultInjector, LossAndCorruptionActOnlyInsideTheirWindows) {
  FaultConfig config;
  config.loss_pct = 100.0;
  config.loss_from_s = 1.0;
  config.loss_until_s = 2.0;
  config.corrupt_pct = 100.0;
  config.corrupt_from_s = 3.0;
  config.corrupt_until_s = 3.5;
  FaultError fe;
  ASSERT_TRUE(validate(config, &fe)) << fe.message();
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  send_numbered(injector, 4000);  // 0..4 s
  const FaultCounters& k = injector.counters();
  EXPECT_NEAR(static_cast<double>(k.dropped_loss), frames_in(config.loss_from_s, config.loss_until_s), kEdgeFrames);
  EXPECT_NEAR(static_cast<double>(k.corrupted), frames_in(config.corrupt_from_s, config.corrupt_until_s), kEdgeFrames);
  for (const drivers::CanFrame& f : bus.frames) {
    const double t_s = static_cast<double>(f.timestamp_ns) * 1e-9 - kStartTime_s;
    EXPECT_FALSE(t_s > config.loss_from_s + kTimestampTol_s && t_s < config.loss_until_s - kTimestampTol_s)
        << "a frame at " << t_s << " s got through";
  }
  EXPECT_TRUE(k.balanced());
}

TEST(FaultInjector, FloodActsOnlyInsideItsWindow) {
  FaultConfig config;
  config.flood_load = 0.5;
  config.flood_from_s = 1.0;
  config.flood_until_s = 1.5;
  test::RecordingSink bus;
  FaultInjector injector(config, bus);
  injector.start(kStartTime_s);
  injector.poll(kStartTime_s + 3.0);
  const double window_s = config.flood_until_s - config.flood_from_s;
  EXPECT_NEAR(static_cast<double>(injector.counters().flood),
              window_s * config.flood_load * config.bitrate_bps / kClassicFrameBits, 1.0);
  for (const drivers::CanFrame& f : bus.frames) {
    const double t_s = static_cast<double>(f.timestamp_ns) * 1e-9 - kStartTime_s;
    EXPECT_GE(t_s, config.flood_from_s - kTimestampTol_s);
    EXPECT_LT(t_s, config.flood_until_s);
  }
}

TEST(FaultInjector, BadConfigNamesTheField) {
  FaultError e;
  FaultConfig c;
  c.loss_pct = 120.0;
  ASSERT_FALSE(validate(c, &e));
  EXPECT_EQ(e.field, "loss_pct");
  EXPECT_NE(e.message().find("120"), std::string::npos);
  c = FaultConfig{};
  c.flood_load = 1.5;
  ASSERT_FALSE(validate(c, &e));
  EXPECT_EQ(e.field, "flood_load");
  c = FaultConfig{};
  c.flood_id_min = 0x7FF;
  c.flood_id_max = 0x700;
  ASSERT_FALSE(validate(c, &e));
  EXPECT_EQ(e.field, "flood_id_min");
  c = FaultConfig{};
  c.corrupt_from_s = 5.0;
  c.corrupt_until_s = 4.0;
  ASSERT_FALSE(validate(c, &e));
  EXPECT_EQ(e.field, "corrupt_until_s");
  c = FaultConfig{};
  c.loss_from_s = -1.0;
  ASSERT_FALSE(validate(c, &e));
  EXPECT_EQ(e.field, "loss_from_s");
}

}  // namespace
}  // namespace wtim::plant
