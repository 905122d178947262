// Our SocketCAN path against the real can-utils on a real vcan0 (label hil):
// candump -L records what our CanSocket sends, with the kernel timestamps our
// reader sees; canplayer replays a log onto vcan0, and our CanSocket and
// candump both read back exactly the logged frames.  The logs stay in the
// run's artefacts (WTIM_HIL_ARTEFACT_DIR).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "support/child_process.hpp"
#include "support/hil_env.hpp"
#include "wtim/drivers/can_socket.hpp"
#include "wtim/drivers/candump_log.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"

namespace wtim::hil {
namespace {

using drivers::CandumpReader;
using drivers::CandumpRecord;
using drivers::CanFrame;
using drivers::CanSocket;

// Hang guards, generous for software emulation; never timing criteria.
constexpr int kToolStartGuardMs = 20000;
constexpr int kToolRunGuardMs = 60000;
constexpr int kReceiveGuardMs = 20000;
constexpr std::int64_t kLogFrameSpacingNs = 2'000'000;  ///< 2 ms between logged frames
constexpr std::int64_t kNsPerUs = 1000;

// ODrive traffic of four wheels as a controller sends it (encoder estimates
// and Iq per tick, a heartbeat every fifth), and one of each other frame kind
// vcan0 carries with the CAN FD MTU: an RTR request, a 29-bit id, an FD frame
// with bit-rate switch.
std::vector<CanFrame> bus_traffic() {
  namespace od = drivers::odrive;
  std::vector<CanFrame> frames;
  for (int tick = 0; tick < 20; ++tick) {
    for (std::uint8_t node = 1; node <= 4; ++node) {
      const float t = static_cast<float>(tick) * 0.01F;
      frames.push_back(od::encode_encoder_estimates(node, {3.0F * t + node, 3.0F + 0.1F * node}));
      frames.push_back(od::encode_iq(node, {2.0F, 1.9F + 0.01F * static_cast<float>(tick)}));
      if (tick % 5 == 0) frames.push_back(od::encode_heartbeat(node, {0, 8, 0, false}));
    }
  }
  frames.push_back(od::encode_request(2, od::Command::kGetBusVoltageCurrent));
  const std::uint8_t bytes[4] = {0xDE, 0xAD, 0xBE, 0xEF};
  CanFrame extended = drivers::make_classic_frame(0, bytes, sizeof(bytes));
  extended.id = 0x1234ABCD;
  extended.extended = true;
  frames.push_back(extended);
  CanFrame fd;
  fd.id = 0x321;
  fd.fd = true;
  fd.fd_flags = drivers::kFdFlagBitRateSwitch;
  fd.len = 48;
  for (std::uint8_t i = 0; i < fd.len; ++i) fd.data[i] = static_cast<std::uint8_t>(3 * i + 1);
  frames.push_back(fd);
  return frames;
}

void expect_same_frames(const std::vector<CanFrame>& expected, const std::vector<CanFrame>& actual,
                        const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const CanFrame& e = expected[i];
    const CanFrame& a = actual[i];
    EXPECT_EQ(a.id, e.id) << what << " frame " << i;
    EXPECT_EQ(a.extended, e.extended) << what << " frame " << i;
    EXPECT_EQ(a.remote, e.remote) << what << " frame " << i;
    EXPECT_EQ(a.fd, e.fd) << what << " frame " << i;
    EXPECT_EQ(a.fd_flags, e.fd_flags) << what << " frame " << i;
    ASSERT_EQ(a.len, e.len) << what << " frame " << i;
    if (!e.remote) {
      EXPECT_EQ(std::memcmp(a.data.data(), e.data.data(), e.len), 0) << what << " frame " << i;
    }
  }
}

std::optional<CanSocket> open_vcan0(bool kernel_timestamps) {
  drivers::CanSocketOptions options;
  options.interface_name = "vcan0";
  options.kernel_timestamps = kernel_timestamps;
  drivers::CanOpenError error;
  std::optional<CanSocket> socket = CanSocket::open(options, error);
  if (!socket) ADD_FAILURE() << error.message();
  return socket;
}

void send_all(CanSocket& socket, const std::vector<CanFrame>& frames) {
  for (const CanFrame& f : frames) {
    drivers::WriteStatus status = socket.transport().write(f).status;
    // The socket's send buffer may fill under emulation; wait it out.
    for (int retry = 0; status == drivers::WriteStatus::kWouldBlock && retry < 1000; ++retry) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      status = socket.transport().write(f).status;
    }
    ASSERT_EQ(status, drivers::WriteStatus::kOk);
  }
}

std::vector<CanFrame> receive(CanSocket& socket, std::size_t count) {
  std::vector<CanFrame> frames;
  CanFrame f;
  while (frames.size() < count && socket.transport().wait_readable(kReceiveGuardMs)) {
    while (frames.size() < count && socket.transport().read(f).status == drivers::ReadStatus::kFrame) {
      frames.push_back(f);
    }
  }
  return frames;
}

std::vector<CanFrame> read_log(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  CandumpReader reader(in);
  CandumpRecord record;
  std::vector<CanFrame> frames;
  for (;;) {
    const CandumpReader::Outcome outcome = reader.next(record);
    if (outcome == CandumpReader::Outcome::kEnd) break;
    if (outcome == CandumpReader::Outcome::kMalformed) {
      ADD_FAILURE() << path << ":" << reader.last_error().line_number << ": "
                    << drivers::log_line_error_name(reader.last_error().reason);
      continue;
    }
    EXPECT_EQ(record.interface(), "vcan0");
    frames.push_back(record.frame);
  }
  return frames;
}

// candump -n N -L vcan0 > log, started and bound to vcan0 before returning.
struct Candump {
  Candump(std::size_t frames, const std::filesystem::path& log)
      : receivers_before(can_receivers("vcan0")),
        process({"candump", "-L", "-n", std::to_string(frames), "vcan0"}, log, log.string() + ".stderr") {
    bound = process.running() &&
            wait_until([this] { return can_receivers("vcan0") > receivers_before; }, kToolStartGuardMs);
  }
  int receivers_before;
  ChildProcess process;
  bool bound = false;
};

class CanUtilsOnVcan : public ::testing::Test {
 protected:
  void SetUp() override { WTIM_HIL_REQUIRE_VCAN0(); }
};

TEST_F(CanUtilsOnVcan, CandumpRecordsOurFramesWithTheKernelTimestampsWeRead) {
  const std::vector<CanFrame> sent = bus_traffic();
  std::optional<CanSocket> rx = open_vcan0(true);
  std::optional<CanSocket> tx = open_vcan0(false);
  ASSERT_TRUE(rx && tx);
  const std::filesystem::path log = artefact_dir() / "candump_of_socket_traffic.log";
  Candump candump(sent.size(), log);
  ASSERT_TRUE(candump.bound) << "candump did not bind to vcan0: " << candump.process.error();

  send_all(*tx, sent);
  const std::vector<CanFrame> ours = receive(*rx, sent.size());
  ASSERT_EQ(candump.process.wait(kToolRunGuardMs), 0) << "candump -n " << sent.size() << " did not finish";

  const std::vector<CanFrame> logged = read_log(log);
  expect_same_frames(sent, ours, "our socket");
  expect_same_frames(sent, logged, "candump -L");
  // One skb per frame, one stamp: candump prints it in microseconds.
  for (std::size_t i = 0; i < std::min(ours.size(), logged.size()); ++i) {
    ASSERT_EQ(ours[i].timestamp_source, drivers::TimestampSource::kKernelSoftware) << i;
    EXPECT_EQ(ours[i].timestamp_ns / kNsPerUs, logged[i].timestamp_ns / kNsPerUs) << "frame " << i;
  }
}

TEST_F(CanUtilsOnVcan, CanplayerReplaysALogThatOurSocketAndCandumpReadBackEqual) {
  std::vector<CanFrame> frames = bus_traffic();
  const std::filesystem::path input = artefact_dir() / "replay_input.log";
  {
    std::ofstream out(input);
    drivers::CandumpWriter writer(out);
    std::int64_t t_ns = 1'797'159'105'000'000'000LL;
    for (CanFrame& f : frames) {
      f.timestamp_ns = t_ns;
      t_ns += kLogFrameSpacingNs;
      ASSERT_TRUE(writer.write(f, "vcan0"));
    }
  }
  std::optional<CanSocket> rx = open_vcan0(true);
  ASSERT_TRUE(rx);
  const std::filesystem::path recorded = artefact_dir() / "candump_of_replay.log";
  Candump candump(frames.size(), recorded);
  ASSERT_TRUE(candump.bound) << "candump did not bind to vcan0: " << candump.process.error();

  ChildProcess player({"canplayer", "-I", input.string()}, artefact_dir() / "canplayer.stdout",
                      artefact_dir() / "canplayer.stderr");
  ASSERT_TRUE(player.running()) << player.error();
  const std::vector<CanFrame> ours = receive(*rx, frames.size());
  EXPECT_EQ(player.wait(kToolRunGuardMs), 0) << "canplayer failed; see canplayer.stderr";
  ASSERT_EQ(candump.process.wait(kToolRunGuardMs), 0) << "candump -n " << frames.size() << " did not finish";

  expect_same_frames(frames, ours, "our socket");
  expect_same_frames(frames, read_log(recorded), "candump -L of the replay");
  // canplayer keeps the log's order and pacing: the stamps never go back.
  for (std::size_t i = 1; i < ours.size(); ++i) EXPECT_GE(ours[i].timestamp_ns, ours[i - 1].timestamp_ns) << i;
}

}  // namespace
}  // namespace wtim::hil
