// The project's own LCM log reader (wtim/io/lcm_log.h) against liblcm's
// writer: the same events, and a corrupt log reported by byte offset instead
// of liblcm's SIGSEGV (issue 14, item 2).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include <lcm/lcm-cpp.hpp>

#include "wheel_state_log.h"
#include "wtim/io/lcm_log.h"
#include "wtim/wheel_state_t.hpp"

namespace wtim {
namespace {

constexpr int kEvents = 5;

std::string temp_log(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("wtim_lcm_log_" + name + "_" + std::to_string(::getpid()) + ".lcmlog"))
      .string();
}

void write_log(const std::string& path) { ASSERT_TRUE(test::write_wheel_state_log(path, kEvents)); }

std::vector<LcmLogEvent> read_all(const std::string& path, LcmLogReader* reader) {
  std::string error;
  EXPECT_TRUE(reader->open(path, &error)) << error;
  std::vector<LcmLogEvent> out;
  LcmLogEvent e;
  while (reader->next(&e)) out.push_back(e);
  return out;
}

TEST(LcmLogReader, ReadsWhatLiblcmWrites) {
  const std::string path = temp_log("round_trip");
  write_log(path);
  LcmLogReader reader;
  const std::vector<LcmLogEvent> events = read_all(path, &reader);
  ASSERT_EQ(events.size(), static_cast<std::size_t>(kEvents));
  for (int i = 0; i < kEvents; ++i) {
    const LcmLogEvent& e = events[static_cast<std::size_t>(i)];
    EXPECT_EQ(e.event_number, i);
    EXPECT_EQ(e.timestamp_us, 1000 + i);
    EXPECT_EQ(e.channel, "WTIM_WHEEL_STATE");
    wtim::wheel_state_t w;
    ASSERT_EQ(w.decode(e.data.data(), 0, static_cast<int>(e.data.size())), static_cast<int>(e.data.size()));
    EXPECT_EQ(w.wheel_index, i);
    EXPECT_DOUBLE_EQ(w.wheel_torque_Nm, 1.5 * i);
  }
  EXPECT_TRUE(reader.corruptions().empty());
  std::filesystem::remove(path);
}

TEST(LcmLogReader, AnAbsurdDataLengthIsReportedAndTheRestIsRead) {
  const std::string path = temp_log("datalen");
  write_log(path);
  LcmLogReader clean;
  const std::vector<LcmLogEvent> events = read_all(path, &clean);
  ASSERT_EQ(events.size(), static_cast<std::size_t>(kEvents));
  // The third event's data length becomes 0x7fffffff (liblcm: calloc fails, fread into NULL).
  const std::uint64_t bad = events[2].offset;
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(bad + 24));
    const char datalen[4] = {0x7f, static_cast<char>(0xff), static_cast<char>(0xff), static_cast<char>(0xff)};
    f.write(datalen, 4);
  }
  LcmLogReader reader;
  const std::vector<LcmLogEvent> read = read_all(path, &reader);
  ASSERT_EQ(reader.corruptions().size(), 1u);
  EXPECT_EQ(reader.corruptions()[0].offset, bad);
  EXPECT_NE(reader.corruptions()[0].reason.find("data length of 2147483647"), std::string::npos)
      << reader.corruptions()[0].reason;
  EXPECT_EQ(reader.corruptions()[0].skipped_bytes, events[3].offset - bad);
  ASSERT_EQ(read.size(), static_cast<std::size_t>(kEvents - 1));
  EXPECT_EQ(read[2].event_number, 3) << "goes on from the next valid event";
  std::filesystem::remove(path);
}

TEST(LcmLogReader, RandomBytesAndTruncationAreReportedNeverACrash) {
  const std::string path = temp_log("random");
  std::mt19937 rng(7);
  {
    std::ofstream f(path, std::ios::binary);
    for (int i = 0; i < 200000; ++i) f.put(static_cast<char>(rng() & 0xff));
  }
  LcmLogReader reader;
  EXPECT_TRUE(read_all(path, &reader).empty());
  ASSERT_FALSE(reader.corruptions().empty());
  EXPECT_EQ(reader.bytes_skipped(), 200000u);
  // A log cut in the middle of its last event.
  write_log(path);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 10);
  LcmLogReader cut;
  EXPECT_EQ(read_all(path, &cut).size(), static_cast<std::size_t>(kEvents - 1));
  ASSERT_EQ(cut.corruptions().size(), 1u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace wtim
