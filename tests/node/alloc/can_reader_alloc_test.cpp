// The node's CAN-reading thread makes no heap allocation in steady state:
// frames over a socketpair, decoded, paired, queued and popped, with the
// malloc hook counting every thread.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "allocation_hook.h"
#include "wtim/drivers/fd_transport.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/node/can_reader.h"
#include "wtim/node/node_config.h"

namespace wtim::node {
namespace {

constexpr int kWarmupRounds = 50;
constexpr int kMeasuredRounds = 500;
constexpr std::chrono::seconds kHangGuard{60};

/// Writes `f`, waiting while the socket's buffer is full (the reader
/// drains it on its own thread).
void send(drivers::FdTransport* bus, const drivers::CanFrame& f) {
  for (;;) {
    const drivers::WriteStatus s = bus->write(f).status;
    if (s == drivers::WriteStatus::kOk) return;
    ASSERT_EQ(s, drivers::WriteStatus::kWouldBlock);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

/// One telemetry round: encoder estimates and Iq of every wheel.
void send_round(const NodeConfig& c, drivers::FdTransport* bus, int round) {
  const std::int64_t t_ns = 1'700'000'000'000'000'000LL + round * 10'000'000LL;
  for (std::size_t w = 0; w < c.wheels.num_wheels; ++w) {
    const std::uint8_t node = c.wheels.wheels[w].node_id;
    drivers::CanFrame e = drivers::odrive::encode_encoder_estimates(node, {0.1F * round, 20.0F});
    drivers::CanFrame i = drivers::odrive::encode_iq(node, {1.0F, 1.0F});
    e.timestamp_ns = i.timestamp_ns = t_ns;
    send(bus, e);
    send(bus, i);
  }
}

/// Sends `rounds` rounds and pops every measurement they complete.
std::uint64_t run(const NodeConfig& c, drivers::FdTransport* bus, CanReader* reader, int first, int rounds) {
  std::uint64_t popped = 0;
  drivers::WheelMeasurement m;
  for (int r = first; r < first + rounds; ++r) {
    send_round(c, bus, r);
    while (reader->pop(m)) ++popped;
  }
  // The reader thread may be slow to be scheduled on a loaded machine (it
  // once missed a 2 s limit in a full ctest -j2 beside two benchmarks): the
  // guard only bounds a hang.
  const std::uint64_t expected = static_cast<std::uint64_t>(rounds) * c.wheels.num_wheels;
  const auto give_up = std::chrono::steady_clock::now() + kHangGuard;
  while (popped < expected && std::chrono::steady_clock::now() < give_up) {
    while (reader->pop(m)) ++popped;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return popped;
}

TEST(CanReaderAllocation, SteadyStateReadingAllocatesNothing) {
  const NodeConfig config = load_node_config(std::string(WTIM_SOURCE_DIR) + "/data/node/sim.toml");
  drivers::UniqueFd a, b;
  int err = 0;
  ASSERT_TRUE(drivers::make_seqpacket_pair(a, b, err)) << err;
  drivers::FdTransport node_end(std::move(a)), bus(std::move(b));
  node_end.enable_kernel_timestamps();
  CanReader reader(config, &node_end);
  ASSERT_TRUE(reader.start());
  ASSERT_EQ(run(config, &bus, &reader, 0, kWarmupRounds), kWarmupRounds * config.wheels.num_wheels);
  long allocations = 0;
  std::uint64_t popped = 0;
  {
    test::CountAllocations count;
    popped = run(config, &bus, &reader, kWarmupRounds, kMeasuredRounds);
    allocations = count.count();
  }
  reader.stop();
  EXPECT_EQ(popped, kMeasuredRounds * config.wheels.num_wheels);
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(reader.counters().queue_overflows, 0u);
}

}  // namespace
}  // namespace wtim::node
