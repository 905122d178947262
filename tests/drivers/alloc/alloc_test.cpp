// The decode paths must not allocate once warmed up.  The project's one
// allocation hook (tests/support/allocation_hook.h) replaces malloc, calloc,
// realloc and operator new in the executable, so that any heap use inside a
// guarded scope is counted, the static wtim_drivers objects' too; with
// WTIM_ALLOC_ABORT=1 it aborts at the first one.  Kept out of sanitizer
// builds (label `alloc`): sanitizers replace the allocator themselves.
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <cstdlib>
#include <string_view>

#include "allocation_hook.h"
#include "wtim/drivers/bus_event.hpp"
#include "wtim/drivers/candump_log.hpp"
#include "wtim/drivers/cia402_tpdo.hpp"
#include "wtim/drivers/fd_transport.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/drivers/wheel_measurement.hpp"

namespace wtim::drivers {
namespace {

using AllocationGuard = test::CountAllocations;  // the one hook (tests/support)

// Where the self-test's pointers escape to, so that the optimizer cannot
// elide the new/delete and malloc/free pairs (it may, since C++14).
void* volatile g_sink = nullptr;

// Proves the counter works, so a zero below means something.
TEST(DriversAlloc, GuardSeesAnAllocation) {
  AllocationGuard guard;
  int* p = new int(3);
  g_sink = p;
  void* q = std::malloc(16);
  g_sink = q;
  const long n = guard.count();
  delete p;
  std::free(q);
  EXPECT_GE(n, 2);
}

// The abort-on-first mode stops inside the allocation, where a debugger
// shows the culprit's stack.
TEST(DriversAllocDeathTest, AbortModeStopsAtTheFirstAllocation) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        const AllocationGuard guard(test::OnAllocation::kAbort);
        g_sink = std::malloc(16);
      },
      "allocation inside a guarded scope");
}

TEST(DriversAlloc, TransportAndDecodersDoNotAllocate) {
  UniqueFd a;
  UniqueFd b;
  int err = 0;
  ASSERT_TRUE(make_seqpacket_pair(a, b, err));
  FdTransport tx(std::move(a));
  FdTransport rx(std::move(b));
  rx.enable_kernel_timestamps();
  odrive::Decoder odrive_decoder;
  const cia402::DecoderConfig cia_config = cia402::default_config({10.0, 2.0, 0.1, 0.001});
  cia402::Decoder cia_decoder(cia_config);
  WheelConfig wheels;
  wheels.num_wheels = 1;
  wheels.wheels[0] = {1, 0, {0.05, 50.0, 0.9}};
  wheels.max_pair_skew_s = 1.0;
  WheelAssembler assembler(wheels);
  BusStateTracker tracker;
  const std::int64_t tpdo_values[3] = {0x0627, 100, 250};

  CanFrame error_frame;
  error_frame.error = true;
  error_frame.id = CAN_ERR_BUSOFF;
  error_frame.len = 8;
  const CanFrame sent[] = {odrive::encode_encoder_estimates(1, {1.0F, 2.0F}), odrive::encode_iq(1, {1.0F, 1.5F}),
                           odrive::encode_heartbeat(1, {0, 8, 0, false}), odrive::encode_iq(1, {1.0F, 1.0e6F}),
                           cia402::encode_tpdo(cia_config.tpdos[0], 1, tpdo_values, 3), error_frame};

  auto one_pass = [&]() {
    std::size_t decoded = 0;
    for (const CanFrame& f : sent) ASSERT_EQ(tx.write(f).status, WriteStatus::kOk);
    CanFrame f;
    odrive::Message m;
    cia402::Sample s;
    WheelMeasurement w;
    BusErrorEvent e;
    while (rx.read(f).status == ReadStatus::kFrame) {
      if (odrive_decoder.decode(f, m).ok()) {
        ++decoded;
        assembler.update(m, w);
      }
      if (cia_decoder.decode(f, s).ok()) assembler.update(s, w);
      if (decode_error_frame(f, e)) tracker.apply(e);
    }
    // Encoder, Iq, heartbeat, and the TPDO at 0x181, which ODrive's id scheme
    // also reads as a heartbeat of node 12.
    EXPECT_EQ(decoded, 4U);
  };
  one_pass();  // warm-up: first use of sockets, locale, etc.
  AllocationGuard guard;
  for (int i = 0; i < 100; ++i) one_pass();
  EXPECT_EQ(guard.count(), 0) << "allocations in the steady-state receive and decode path";
  EXPECT_EQ(tracker.state(), BusState::kBusOff);
}

TEST(DriversAlloc, CandumpLineParseAndFormatDoNotAllocate) {
  constexpr std::string_view kLines[] = {
      "(1436509052.249713) can0 12D#0000000000000000",
      "(1436509052.249713) can1 321##3112233445566778899AABBCC",
      "(1436509052.249713) can0 123#R4 R",
      "(1436509052.249713) can0 20000040#0000000000000000",
      "(1436509052.249713) can0 123#0Z",
  };
  CandumpRecord r;
  char buf[kMaxCandumpLineBytes];
  std::size_t total = 0;
  for (std::string_view line : kLines) parse_candump_line(line, r);
  AllocationGuard guard;
  for (int i = 0; i < 100; ++i) {
    for (std::string_view line : kLines) {
      if (parse_candump_line(line, r) == LogLineError::kNone) {
        total += format_candump_line(r.frame, r.interface(), buf, sizeof(buf));
      }
    }
  }
  EXPECT_EQ(guard.count(), 0);
  EXPECT_GT(total, 0U);
}

}  // namespace
}  // namespace wtim::drivers
