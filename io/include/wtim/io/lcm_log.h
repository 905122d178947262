// The LCM log format (lcm-logger's files), read by the project itself.
//
// Each event: sync word 0xEDA1DA01, int64 event number, int64 timestamp
// [us], int32 channel length, int32 data length, the channel name, the data;
// big-endian (LCM's "Log File Format").  liblcm's reader trusts each header:
// a data length of 0x7fffffff made its calloc fail and fread write through
// NULL (SIGSEGV).  This one checks every header against the bytes left in the
// file, reports a corrupt region with its byte offset, and goes on from the
// next valid event, counting what it skipped.  Hand-written because the
// format is small and documented and the maintained reader is what crashes.
#pragma once

#include <cstdint>
#include <istream>
#include <memory>
#include <string>
#include <vector>

namespace wtim {

struct LcmLogEvent {
  std::int64_t event_number = 0;
  std::int64_t timestamp_us = 0;
  std::string channel;
  std::vector<std::uint8_t> data;
  std::uint64_t offset = 0;  ///< of its sync word in the file
};

struct LcmLogCorruption {
  std::uint64_t offset = 0;  ///< where the bad header or truncated event starts
  std::uint64_t skipped_bytes = 0;
  std::string reason;
};

class LcmLogReader {
 public:
  /// LCM's own limit on a channel name.
  static constexpr std::int32_t kMaxChannelBytes = 256;

  /// False with the reason in *error when the file cannot be opened.
  bool open(const std::string& path, std::string* error);
  /// Any seekable stream of a log (in memory, for tests and fuzzing).
  void open(std::unique_ptr<std::istream> in);
  /// The next valid event, or false at the end of the file.
  bool next(LcmLogEvent* event);

  const std::vector<LcmLogCorruption>& corruptions() const { return corruptions_; }
  std::uint64_t events_read() const { return events_; }
  std::uint64_t bytes_skipped() const;

 private:
  enum class Header { kValid, kInvalid, kTruncated };
  Header read_header(std::uint64_t at, LcmLogEvent* event, std::int32_t* channel_len, std::int32_t* data_len,
                     std::string* reason);
  bool read_at(std::uint64_t at, void* out, std::size_t n);
  /// The offset of the next valid event at or after `from`, or the file's size.
  std::uint64_t resync(std::uint64_t from);

  std::unique_ptr<std::istream> in_;
  std::uint64_t size_ = 0;
  std::uint64_t position_ = 0;
  std::uint64_t events_ = 0;
  std::vector<LcmLogCorruption> corruptions_;
};

}  // namespace wtim
