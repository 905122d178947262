// The LCM log reader's target: bytes as a whole log file, as wtim-node
// --replay-lcm reads it.  Promises: it ends; every byte is either in an event
// or in a reported corrupt region, in order; events never reach past the end.
#include <memory>
#include <sstream>
#include <string>

#include "fuzz_targets.hpp"
#include "promise.hpp"
#include "wtim/io/lcm_log.h"

namespace wtim::fuzz {

int lcm_log(const std::uint8_t* data, std::size_t size) {
  LcmLogReader reader;
  reader.open(std::make_unique<std::istringstream>(std::string(reinterpret_cast<const char*>(data), size)));
  constexpr std::uint64_t kHeaderBytes = 28;
  std::uint64_t in_events = 0, last_end = 0;
  LcmLogEvent e;
  while (reader.next(&e)) {
    WTIM_FUZZ_REQUIRE(e.offset >= last_end);
    WTIM_FUZZ_REQUIRE(!e.channel.empty() && e.channel.size() <= LcmLogReader::kMaxChannelBytes);
    last_end = e.offset + kHeaderBytes + e.channel.size() + e.data.size();
    WTIM_FUZZ_REQUIRE(last_end <= size);
    in_events += kHeaderBytes + e.channel.size() + e.data.size();
  }
  WTIM_FUZZ_REQUIRE(in_events + reader.bytes_skipped() == size);
  return 0;
}

}  // namespace wtim::fuzz
