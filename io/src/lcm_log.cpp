#include "wtim/io/lcm_log.h"

#include <algorithm>
#include <array>
#include <fstream>

namespace wtim {

namespace {
constexpr std::uint32_t kSyncWord = 0xEDA1DA01u;
constexpr std::uint64_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;

std::uint64_t big_endian(const std::uint8_t* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}
}  // namespace

bool LcmLogReader::open(const std::string& path, std::string* error) {
  auto file = std::make_unique<std::ifstream>(path, std::ios::binary);
  if (!*file) {
    if (error != nullptr) *error = "cannot open '" + path + "'";
    return false;
  }
  open(std::move(file));
  return true;
}

void LcmLogReader::open(std::unique_ptr<std::istream> in) {
  in_ = std::move(in);
  in_->seekg(0, std::ios::end);
  const std::streamoff end = in_->tellg();
  size_ = end > 0 ? static_cast<std::uint64_t>(end) : 0;
  in_->seekg(0);
  position_ = events_ = 0;
  corruptions_.clear();
}

bool LcmLogReader::read_at(std::uint64_t at, void* out, std::size_t n) {
  in_->clear();
  in_->seekg(static_cast<std::streamoff>(at));
  in_->read(static_cast<char*>(out), static_cast<std::streamsize>(n));
  return static_cast<std::size_t>(in_->gcount()) == n;
}

LcmLogReader::Header LcmLogReader::read_header(std::uint64_t at, LcmLogEvent* e, std::int32_t* channel_len,
                                               std::int32_t* data_len, std::string* reason) {
  std::array<std::uint8_t, kHeaderBytes> h{};
  if (at + kHeaderBytes > size_ || !read_at(at, h.data(), h.size())) {
    *reason = "a truncated event header (" + std::to_string(size_ - at) + " bytes left)";
    return Header::kTruncated;
  }
  if (big_endian(h.data(), 4) != kSyncWord) {
    *reason = "no sync word";
    return Header::kInvalid;
  }
  e->event_number = static_cast<std::int64_t>(big_endian(h.data() + 4, 8));
  e->timestamp_us = static_cast<std::int64_t>(big_endian(h.data() + 12, 8));
  *channel_len = static_cast<std::int32_t>(big_endian(h.data() + 20, 4));
  *data_len = static_cast<std::int32_t>(big_endian(h.data() + 24, 4));
  const std::uint64_t left = size_ - at - kHeaderBytes;
  if (*channel_len <= 0 || *channel_len > kMaxChannelBytes) {
    *reason = "a channel length of " + std::to_string(*channel_len);
    return Header::kInvalid;
  }
  if (*data_len < 0 || static_cast<std::uint64_t>(*channel_len) + static_cast<std::uint64_t>(*data_len) > left) {
    *reason = "a data length of " + std::to_string(*data_len) + " with " + std::to_string(left) +
              " bytes left in the file";
    return Header::kInvalid;
  }
  return Header::kValid;
}

std::uint64_t LcmLogReader::resync(std::uint64_t from) {
  // In blocks: a log of random bytes is scanned at file speed, not one seek
  // per byte.  Blocks overlap by 3 bytes so that no sync word is split.
  constexpr std::size_t kBlock = 1 << 16;
  std::vector<std::uint8_t> block(kBlock);
  LcmLogEvent probe;
  std::int32_t channel_len = 0, data_len = 0;
  std::string ignored;
  for (std::uint64_t start = from; start + 4 <= size_; start += kBlock - 3) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(kBlock, size_ - start));
    if (!read_at(start, block.data(), n)) break;
    for (std::size_t i = 0; i + 4 <= n; ++i) {
      if (big_endian(block.data() + i, 4) != kSyncWord) continue;
      if (read_header(start + i, &probe, &channel_len, &data_len, &ignored) == Header::kValid) return start + i;
    }
    if (n < kBlock) break;
  }
  return size_;
}

bool LcmLogReader::next(LcmLogEvent* e) {
  while (position_ < size_) {
    std::int32_t channel_len = 0, data_len = 0;
    std::string reason;
    const Header h = read_header(position_, e, &channel_len, &data_len, &reason);
    if (h == Header::kValid) {
      e->offset = position_;
      e->channel.resize(static_cast<std::size_t>(channel_len));
      e->data.resize(static_cast<std::size_t>(data_len));
      read_at(position_ + kHeaderBytes, e->channel.data(), e->channel.size());
      if (data_len > 0) read_at(position_ + kHeaderBytes + channel_len, e->data.data(), e->data.size());
      position_ += kHeaderBytes + static_cast<std::uint64_t>(channel_len) + static_cast<std::uint64_t>(data_len);
      ++events_;
      return true;
    }
    // Corrupt from here: find the next sync word whose header is valid.
    LcmLogCorruption c{position_, 0, reason};
    const std::uint64_t at = resync(position_ + 1);
    c.skipped_bytes = at - position_;
    corruptions_.push_back(c);
    position_ = at;
  }
  return false;
}

std::uint64_t LcmLogReader::bytes_skipped() const {
  std::uint64_t n = 0;
  for (const LcmLogCorruption& c : corruptions_) n += c.skipped_bytes;
  return n;
}

}  // namespace wtim
