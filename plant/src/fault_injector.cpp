#include "wtim/plant/fault_injector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "wtim/drivers/little_endian.hpp"
#include "wtim/drivers/odrive_can_simple.hpp"

namespace wtim::plant {

namespace {

constexpr double kPercent = 100.0;
constexpr double kMillisecondsToNanoseconds = 1e6;
constexpr double kSecondsToNanoseconds = 1e9;

bool fail(FaultError* error, const char* field, double value, const char* reason) {
  *error = FaultError{field, value, reason};
  return false;
}

bool percent(double v) { return std::isfinite(v) && v >= 0.0 && v <= kPercent; }

/// A window [from, until): from finite and >= 0, until > from (infinite: to the end).
bool window(FaultError* e, const char* from_field, double from_s, const char* until_field, double until_s) {
  if (!(std::isfinite(from_s) && from_s >= 0.0)) return fail(e, from_field, from_s, "must be finite and >= 0");
  if (!(until_s > from_s)) return fail(e, until_field, until_s, "must be greater than the window's start");
  return true;
}
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

/// Later release first out of std::push_heap's max-heap: a min-heap on time, then sequence.
template <typename Held>
bool later(const Held& a, const Held& b) {
  return a.release_ns != b.release_ns ? a.release_ns > b.release_ns : a.sequence > b.sequence;
}

}  // namespace

std::string FaultError::message() const {
  std::ostringstream os;
  os << "fault '" << field << "' = " << value << " " << reason;
  return os.str();
}

bool validate(const FaultConfig& c, FaultError* e) {
  if (!percent(c.loss_pct)) return fail(e, "loss_pct", c.loss_pct, "must be in [0, 100]");
  if (!percent(c.burst_pct)) return fail(e, "burst_pct", c.burst_pct, "must be in [0, 100]");
  if (c.burst_frames < 1) return fail(e, "burst_frames", c.burst_frames, "must be >= 1");
  if (!percent(c.corrupt_pct)) return fail(e, "corrupt_pct", c.corrupt_pct, "must be in [0, 100]");
  if (!non_negative(c.delay_ms)) return fail(e, "delay_ms", c.delay_ms, "must be >= 0");
  if (!non_negative(c.jitter_ms)) return fail(e, "jitter_ms", c.jitter_ms, "must be >= 0");
  if (!std::isfinite(c.stall_at_s)) return fail(e, "stall_at_s", c.stall_at_s, "must be finite (< 0: no stall)");
  if (!non_negative(c.stall_ms)) return fail(e, "stall_ms", c.stall_ms, "must be >= 0");
  if (!(std::isfinite(c.flood_load) && c.flood_load >= 0.0 && c.flood_load <= 1.0)) {
    return fail(e, "flood_load", c.flood_load, "must be in [0, 1], a fraction of the bitrate");
  }
  if (!(std::isfinite(c.bitrate_bps) && c.bitrate_bps > 0.0))
    return fail(e, "bitrate_bps", c.bitrate_bps, "must be > 0");
  if (c.flood_id_max > drivers::kStandardIdMask) {
    return fail(e, "flood_id_max", c.flood_id_max, "must be a standard (11-bit) id");
  }
  if (c.flood_id_min > c.flood_id_max) return fail(e, "flood_id_min", c.flood_id_min, "must be <= flood_id_max");
  if (c.max_pending < 1) return fail(e, "max_pending", static_cast<double>(c.max_pending), "must be >= 1");
  return window(e, "loss_from_s", c.loss_from_s, "loss_until_s", c.loss_until_s) &&
         window(e, "corrupt_from_s", c.corrupt_from_s, "corrupt_until_s", c.corrupt_until_s) &&
         window(e, "flood_from_s", c.flood_from_s, "flood_until_s", c.flood_until_s);
}

FaultInjector::FaultInjector(const FaultConfig& config, FrameSink& downstream)
    : config_(config), downstream_(downstream), rng_(config.seed) {
  held_.reserve(config.max_pending);
  const double frames_per_s = config.flood_load * config.bitrate_bps / kClassicFrameBits;
  flood_period_ns_ = frames_per_s > 0.0 ? kSecondsToNanoseconds / frames_per_s : 0.0;
}

void FaultInjector::start(double time_s) { ensure_started(std::llround(time_s * kSecondsToNanoseconds)); }

void FaultInjector::ensure_started(std::int64_t time_ns) {
  if (started_) return;
  started_ = true;
  start_ns_ = time_ns;
  stall_start_ns_ = start_ns_ + std::llround(config_.stall_at_s * kSecondsToNanoseconds);
  stall_end_ns_ = stall_start_ns_ + std::llround(config_.stall_ms * kMillisecondsToNanoseconds);
}

void FaultInjector::send(const drivers::CanFrame& in) {
  const std::int64_t time_ns = in.timestamp_ns;
  ensure_started(time_ns);
  release_until(time_ns, false);  // what is due before this frame goes first
  ++counters_.received;
  if (lose(time_ns)) return;
  drivers::CanFrame frame = in;
  const bool corrupted = corrupt(frame, time_ns);
  const std::int64_t release_ns = release_time(time_ns);
  if (release_ns > time_ns) {
    hold(frame, release_ns, corrupted);
  } else {
    deliver(frame, time_ns, corrupted);
  }
}

void FaultInjector::poll(double time_s) {
  const std::int64_t time_ns = std::llround(time_s * kSecondsToNanoseconds);
  ensure_started(time_ns);
  release_until(time_ns, false);
}

void FaultInjector::flush() { release_until(std::numeric_limits<std::int64_t>::max(), true); }

bool FaultInjector::in_window(std::int64_t time_ns, double from_s, double until_s) const {
  const double since_start_s = static_cast<double>(time_ns - start_ns_) / kSecondsToNanoseconds;
  return since_start_s >= from_s && since_start_s < until_s;
}

bool FaultInjector::lose(std::int64_t time_ns) {
  if (!in_window(time_ns, config_.loss_from_s, config_.loss_until_s)) {
    burst_left_ = 0;  // a burst ends with its window
    return false;
  }
  if (burst_left_ > 0) {
    --burst_left_;
    ++counters_.dropped_burst;
    return true;
  }
  if (config_.burst_pct > 0.0 && uniform() * kPercent < config_.burst_pct) {
    burst_left_ = config_.burst_frames - 1;
    ++counters_.bursts;
    ++counters_.dropped_burst;
    return true;
  }
  if (config_.loss_pct > 0.0 && uniform() * kPercent < config_.loss_pct) {
    ++counters_.dropped_loss;
    return true;
  }
  return false;
}

bool FaultInjector::corrupt(drivers::CanFrame& frame, std::int64_t time_ns) {
  if (!in_window(time_ns, config_.corrupt_from_s, config_.corrupt_until_s)) return false;
  if (!(config_.corrupt_pct > 0.0 && uniform() * kPercent < config_.corrupt_pct)) return false;
  // Alternate the two kinds; a heartbeat has no float, so it gets a wrong DLC.
  const bool has_float =
      frame.len == drivers::odrive::kPayloadBytes &&
      drivers::odrive::command_of(frame.id) != static_cast<std::uint8_t>(drivers::odrive::Command::kHeartbeat);
  const bool nan = has_float && !corrupt_dlc_next_;
  corrupt_dlc_next_ = !corrupt_dlc_next_;
  if (nan) {
    drivers::store_f32_le(&frame.data[0], std::numeric_limits<float>::quiet_NaN());
    ++counters_.corrupted_nan;
  } else {
    // Any classic length but the right one (0..7 for the 8-byte messages).
    const auto wrong = static_cast<std::uint8_t>(std::min(7.0, std::floor(uniform() * 8.0)));
    frame.len = wrong == frame.len ? static_cast<std::uint8_t>((wrong + 1) % 8) : wrong;
    ++counters_.corrupted_dlc;
  }
  return true;
}

bool FaultInjector::in_stall(std::int64_t time_ns) const {
  return config_.stall_at_s >= 0.0 && time_ns >= stall_start_ns_ && time_ns < stall_end_ns_;
}

std::int64_t FaultInjector::release_time(std::int64_t time_ns) {
  double late_ns = config_.delay_ms * kMillisecondsToNanoseconds;
  if (config_.jitter_ms > 0.0) late_ns += uniform() * config_.jitter_ms * kMillisecondsToNanoseconds;
  std::int64_t release_ns = time_ns + std::llround(late_ns);
  if (in_stall(release_ns)) {
    release_ns = stall_end_ns_;
    ++counters_.stalled;
  }
  return release_ns;
}

void FaultInjector::hold(const drivers::CanFrame& frame, std::int64_t release_ns, bool corrupted) {
  if (held_.size() >= config_.max_pending) {
    ++counters_.dropped_overflow;
    return;
  }
  held_.push_back(Held{release_ns, sequence_++, frame, corrupted});
  std::push_heap(held_.begin(), held_.end(), later<Held>);
  ++counters_.pending;
  ++counters_.delayed;
}

std::int64_t FaultInjector::next_flood_ns() {
  if (flood_period_ns_ <= 0.0) return std::numeric_limits<std::int64_t>::max();
  std::int64_t t_ns = start_ns_ + std::llround(static_cast<double>(flood_ticks_) * flood_period_ns_);
  const double from_ns = config_.flood_from_s * kSecondsToNanoseconds;
  if (static_cast<double>(t_ns - start_ns_) < from_ns) {  // the flood has not begun: its first tick
    flood_ticks_ = static_cast<std::uint64_t>(std::ceil(from_ns / flood_period_ns_));
    t_ns = start_ns_ + std::llround(static_cast<double>(flood_ticks_) * flood_period_ns_);
  }
  if (in_stall(t_ns)) {  // a stalled bus carries no one's frames
    flood_ticks_ =
        static_cast<std::uint64_t>(std::ceil(static_cast<double>(stall_end_ns_ - start_ns_) / flood_period_ns_));
    t_ns = start_ns_ + std::llround(static_cast<double>(flood_ticks_) * flood_period_ns_);
  }
  // Its start is the tick above: only its end is checked here.
  if (static_cast<double>(t_ns - start_ns_) >= config_.flood_until_s * kSecondsToNanoseconds) {
    return std::numeric_limits<std::int64_t>::max();
  }
  return t_ns;
}

void FaultInjector::release_until(std::int64_t time_ns, bool everything) {
  for (;;) {
    const bool any_held = !held_.empty();
    const std::int64_t held_ns = any_held ? held_.front().release_ns : std::numeric_limits<std::int64_t>::max();
    const std::int64_t flood_ns = everything ? std::numeric_limits<std::int64_t>::max() : next_flood_ns();
    if (any_held && held_ns <= flood_ns && held_ns <= time_ns) {
      std::pop_heap(held_.begin(), held_.end(), later<Held>);
      const Held h = held_.back();
      held_.pop_back();
      --counters_.pending;
      deliver(h.frame, h.release_ns, h.corrupted);
    } else if (!everything && flood_ns < held_ns && flood_ns <= time_ns) {
      send_flood(flood_ns);
    } else {
      return;
    }
  }
}

void FaultInjector::send_flood(std::int64_t time_ns) {
  const std::uint32_t span = config_.flood_id_max - config_.flood_id_min + 1;
  drivers::CanFrame frame;
  frame.id = config_.flood_id_min + static_cast<std::uint32_t>(flood_ticks_ % span);
  frame.len = drivers::kClassicCanMaxDataBytes;
  drivers::store_u32_le(&frame.data[0], static_cast<std::uint32_t>(flood_ticks_));
  frame.timestamp_ns = time_ns;
  frame.timestamp_source = drivers::TimestampSource::kUserspace;
  ++flood_ticks_;
  ++counters_.flood;
  downstream_.send(frame);
}

void FaultInjector::deliver(drivers::CanFrame frame, std::int64_t time_ns, bool corrupted) {
  frame.timestamp_ns = time_ns;
  ++(corrupted ? counters_.corrupted : counters_.delivered);
  downstream_.send(frame);
}

}  // namespace wtim::plant
