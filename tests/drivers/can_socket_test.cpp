#include "wtim/drivers/can_socket.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <string>

namespace wtim::drivers {
namespace {

bool kernel_has_can() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, 1 /*CAN_RAW*/);
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

/// vcan0 is mandatory when CI requires it (WTIM_REQUIRE_VCAN=1) and this run
/// is the HIL runner's (hil/run_on_vcan.sh sets WTIM_HIL_ARTEFACT_DIR, natively
/// and in the QEMU guest).  The same tests in the host's unit run, on a kernel
/// without CAN, skip: ctest -L hil (hil.drivers_can_socket) runs them on vcan0.
bool vcan_required() {
  const char* v = std::getenv("WTIM_REQUIRE_VCAN");
  return v != nullptr && std::string(v) == "1" && std::getenv("WTIM_HIL_ARTEFACT_DIR") != nullptr;
}

TEST(CanSocket, BadInterfaceNameIsAnErrorValue) {
  CanSocketOptions options;
  options.interface_name = "this_name_is_far_too_long_for_ifnamsiz";
  CanOpenError error;
  EXPECT_FALSE(CanSocket::open(options, error).has_value());
  EXPECT_EQ(error.step, CanOpenStep::kBadInterfaceName);
  EXPECT_NE(error.message().find(options.interface_name), std::string::npos);
  options.interface_name.clear();
  EXPECT_FALSE(CanSocket::open(options, error).has_value());
}

// On a kernel without CAN (this project's CI), opening must fail with a
// clear value that names the interface and the cause, not crash.
TEST(CanSocket, KernelWithoutCanGivesAClearError) {
  if (kernel_has_can()) GTEST_SKIP() << "this kernel has SocketCAN; the no-CAN path cannot be shown here";
  CanSocketOptions options;
  options.interface_name = "can7";
  CanOpenError error;
  const std::optional<CanSocket> socket = CanSocket::open(options, error);
  ASSERT_FALSE(socket.has_value());
  EXPECT_EQ(error.step, CanOpenStep::kSocket);
  EXPECT_EQ(error.sys_errno, EAFNOSUPPORT);
  const std::string text = error.message();
  EXPECT_NE(text.find("'can7'"), std::string::npos) << text;
  EXPECT_NE(text.find("EAFNOSUPPORT"), std::string::npos) << text;
  EXPECT_NE(text.find("SocketCAN"), std::string::npos) << text;
}

TEST(CanSocket, MissingInterfaceIsNamed) {
  if (!kernel_has_can()) GTEST_SKIP() << "no SocketCAN in this kernel (EAFNOSUPPORT)";
  CanSocketOptions options;
  options.interface_name = "nosuchcan0";
  CanOpenError error;
  ASSERT_FALSE(CanSocket::open(options, error).has_value());
  EXPECT_EQ(error.step, CanOpenStep::kInterfaceIndex);
  EXPECT_NE(error.message().find("nosuchcan0"), std::string::npos);
}

// Runs where vcan0 exists (the QEMU HIL guest): a frame sent on one socket
// arrives, filtered and kernel-stamped, on another.
TEST(CanSocket, VcanLoopbackWithFilterAndTimestamp) {
  if (!kernel_has_can() || ::if_nametoindex("vcan0") == 0) {
    if (vcan_required()) FAIL() << "WTIM_REQUIRE_VCAN=1 but vcan0 is missing";
    GTEST_SKIP() << "no vcan0: ctest -L hil runs this on vcan0 (WTIM_REQUIRE_VCAN=1 there makes it a failure)";
  }
  CanSocketOptions rx_options;
  rx_options.interface_name = "vcan0";
  rx_options.filters = {{0x123, 0x7FF, false}};
  CanOpenError error;
  std::optional<CanSocket> rx = CanSocket::open(rx_options, error);
  ASSERT_TRUE(rx.has_value()) << error.message();
  CanSocketOptions tx_options;
  tx_options.interface_name = "vcan0";
  std::optional<CanSocket> tx = CanSocket::open(tx_options, error);
  ASSERT_TRUE(tx.has_value()) << error.message();
  const std::uint8_t other_bytes[1] = {0x99};
  const std::uint8_t bytes[2] = {0x12, 0x34};
  ASSERT_EQ(tx->transport().write(make_classic_frame(0x124, other_bytes, 1)).status, WriteStatus::kOk);
  ASSERT_EQ(tx->transport().write(make_classic_frame(0x123, bytes, 2)).status, WriteStatus::kOk);
  ASSERT_TRUE(rx->transport().wait_readable(1000));
  CanFrame f;
  ASSERT_EQ(rx->transport().read(f).status, ReadStatus::kFrame);
  EXPECT_EQ(f.id, 0x123U) << "0x124 must be filtered out";
  EXPECT_EQ(f.len, 2);
  EXPECT_TRUE(f.timestamp_source == TimestampSource::kKernelSoftware ||
              f.timestamp_source == TimestampSource::kKernelHardware);
  EXPECT_EQ(rx->transport().read(f).status, ReadStatus::kWouldBlock) << "non-blocking, nothing else passed";
}

// A reader that falls behind loses frames in the kernel, and knows how many:
// a small receive buffer, a burst it does not read, then every written frame
// is either read or in the kernel's drop count (SO_RXQ_OVFL).
TEST(CanSocket, VcanCountsTheFramesAFullReceiveQueueDrops) {
  if (!kernel_has_can() || ::if_nametoindex("vcan0") == 0) {
    if (vcan_required()) FAIL() << "WTIM_REQUIRE_VCAN=1 but vcan0 is missing";
    GTEST_SKIP() << "no vcan0";
  }
  constexpr int kSmallBuffer_bytes = 4096;  // the kernel's minimum is about this: a few frames
  constexpr std::uint32_t kBurst = 2000;
  CanSocketOptions rx_options;
  rx_options.interface_name = "vcan0";
  rx_options.filters = {{0x321, 0x7FF, false}};
  rx_options.receive_buffer_bytes = kSmallBuffer_bytes;
  CanOpenError error;
  std::optional<CanSocket> rx = CanSocket::open(rx_options, error);
  ASSERT_TRUE(rx.has_value()) << error.message();
  CanSocketOptions tx_options;
  tx_options.interface_name = "vcan0";
  std::optional<CanSocket> tx = CanSocket::open(tx_options, error);
  ASSERT_TRUE(tx.has_value()) << error.message();
  std::uint32_t written = 0;
  for (std::uint32_t i = 0; i < kBurst; ++i) {
    std::uint8_t bytes[4];
    std::memcpy(bytes, &i, sizeof bytes);
    if (tx->transport().write(make_classic_frame(0x321, bytes, 4)).status == WriteStatus::kOk) ++written;
  }
  ASSERT_GT(written, 0u);
  ASSERT_TRUE(rx->transport().wait_readable(1000));
  CanFrame f;
  std::uint64_t read = 0;
  while (rx->transport().read(f).status == ReadStatus::kFrame) ++read;
  // The kernel stamps its running total on each frame as it queues it: the
  // frames that filled the queue came before the drops, so one more frame
  // brings the total.
  ASSERT_EQ(tx->transport().write(make_classic_frame(0x321, nullptr, 0)).status, WriteStatus::kOk);
  ++written;
  ASSERT_TRUE(rx->transport().wait_readable(1000));
  while (rx->transport().read(f).status == ReadStatus::kFrame) ++read;
  const std::uint64_t dropped = rx->transport().counters().kernel_drops;
  EXPECT_GT(dropped, 0u) << "a " << kSmallBuffer_bytes << "-byte buffer held all " << written << " frames";
  EXPECT_EQ(read + dropped, written);
}

// With `ip link set vcan0 mtu 72` the interface offers CAN FD, and the socket
// takes it; 64-byte frames with BRS then travel as they are.
TEST(CanSocket, VcanCarriesFdFramesWhenTheMtuAllowsIt) {
  if (!kernel_has_can() || ::if_nametoindex("vcan0") == 0) {
    if (vcan_required()) FAIL() << "WTIM_REQUIRE_VCAN=1 but vcan0 is missing";
    GTEST_SKIP() << "no vcan0";
  }
  CanSocketOptions options;
  options.interface_name = "vcan0";
  options.filters = {{0x1ABCDE, kExtendedIdMask, true}};
  CanOpenError error;
  std::optional<CanSocket> rx = CanSocket::open(options, error);
  ASSERT_TRUE(rx.has_value()) << error.message();
  options.filters.clear();
  std::optional<CanSocket> tx = CanSocket::open(options, error);
  ASSERT_TRUE(tx.has_value()) << error.message();
  if (!tx->fd_enabled()) {
    if (vcan_required()) FAIL() << "vcan0 has no CAN FD MTU (ip link set vcan0 mtu 72)";
    GTEST_SKIP() << "vcan0 MTU is not CANFD_MTU";
  }
  CanFrame fd;
  fd.id = 0x1ABCDE;
  fd.extended = true;
  fd.fd = true;
  fd.fd_flags = kFdFlagBitRateSwitch;
  fd.len = 64;
  for (std::uint8_t i = 0; i < 64; ++i) fd.data[i] = static_cast<std::uint8_t>(255 - i);
  CanFrame standard_same_low_bits = make_classic_frame(0x4DE, nullptr, 0);  // must not pass the EFF filter
  ASSERT_EQ(tx->transport().write(standard_same_low_bits).status, WriteStatus::kOk);
  ASSERT_EQ(tx->transport().write(fd).status, WriteStatus::kOk);
  ASSERT_TRUE(rx->transport().wait_readable(1000));
  CanFrame f;
  ASSERT_EQ(rx->transport().read(f).status, ReadStatus::kFrame);
  EXPECT_TRUE(f.fd);
  EXPECT_TRUE(f.extended);
  EXPECT_EQ(f.id, 0x1ABCDEU);
  EXPECT_EQ(f.fd_flags, kFdFlagBitRateSwitch);
  ASSERT_EQ(f.len, 64);
  EXPECT_EQ(f.data[63], 192);
  EXPECT_EQ(rx->transport().read(f).status, ReadStatus::kWouldBlock);
}

}  // namespace
}  // namespace wtim::drivers
