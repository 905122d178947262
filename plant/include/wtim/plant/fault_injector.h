// Faults between the plant and the bus (issue 5, scenario 3): frame loss,
// loss bursts, delay and jitter, a bus stall, corrupted frames, and a flood
// of unrelated ids.  It counts everything it did, so that a test can account
// for every frame the plant sent:
//   received = delivered + corrupted + dropped_loss + dropped_burst + dropped_overflow + pending.
//
// Capacity is taken at construction; send() and poll() do not allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "wtim/plant/frame_sink.h"

namespace wtim::plant {

/// Times are [s] since the injector's start (its first frame or poll).
/// Loss, corruption and the flood act only inside their [from, until)
/// window, so that one run can have its faults one after another and each
/// be seen on its own (HIL scenario 3); by default they act all along.
struct FaultConfig {
  double loss_pct = 0.0;               ///< [%] each frame lost independently
  double loss_from_s = 0.0;            ///< [s] loss (and bursts) from here ...
  double loss_until_s = std::numeric_limits<double>::infinity();  ///< [s] ... until here
  double burst_pct = 0.0;              ///< [%] chance per frame that a loss burst starts
  std::uint32_t burst_frames = 10;     ///< frames lost in one burst, this one included
  double delay_ms = 0.0;               ///< [ms] added to every frame
  double jitter_ms = 0.0;              ///< [ms] plus uniform [0, jitter) per frame: frames may reorder
  double stall_at_s = -1.0;            ///< [s] bus stall start; < 0 for none
  double stall_ms = 0.0;               ///< [ms] frames sent in the stall are held until its end
  double corrupt_pct = 0.0;            ///< [%] delivered corrupted: wrong DLC, or a NaN float
  double corrupt_from_s = 0.0;         ///< [s]
  double corrupt_until_s = std::numeric_limits<double>::infinity();  ///< [s]
  double flood_load = 0.0;             ///< [-] fraction of the bitrate taken by foreign frames
  double flood_from_s = 0.0;           ///< [s]
  double flood_until_s = std::numeric_limits<double>::infinity();  ///< [s]
  double bitrate_bps = 1.0e6;          ///< [bit/s] of the bus the flood loads
  std::uint32_t flood_id_min = 0x700;  ///< standard ids the flood cycles through
  std::uint32_t flood_id_max = 0x7FF;
  std::size_t max_pending = 16384;  ///< frames held at once (delay, stall); beyond: dropped_overflow
  std::uint64_t seed = 2;
};

/// Nominal length of a classic 8-byte standard-id frame on the wire [bit]:
/// 44 bits of frame, 64 of data, 3 of interframe space, without stuff bits.
constexpr double kClassicFrameBits = 111.0;

struct FaultCounters {
  std::uint64_t received = 0;       ///< frames from the plant
  std::uint64_t delivered = 0;      ///< plant frames passed on intact
  std::uint64_t corrupted = 0;      ///< plant frames passed on corrupted (dlc + nan)
  std::uint64_t corrupted_dlc = 0;  ///< ... with a wrong DLC
  std::uint64_t corrupted_nan = 0;  ///< ... with a NaN float
  std::uint64_t dropped_loss = 0;
  std::uint64_t dropped_burst = 0;
  std::uint64_t bursts = 0;            ///< loss bursts started
  std::uint64_t dropped_overflow = 0;  ///< more than max_pending held
  std::uint64_t delayed = 0;           ///< frames that went through the hold queue
  std::uint64_t stalled = 0;           ///< frames held by the stall
  std::uint64_t flood = 0;             ///< foreign frames sent
  std::uint64_t pending = 0;           ///< held now

  std::uint64_t dropped() const { return dropped_loss + dropped_burst + dropped_overflow; }
  /// True when every received frame is delivered, corrupted, dropped or pending.
  bool balanced() const { return received == delivered + corrupted + dropped() + pending; }
};

struct FaultError {
  std::string field;
  double value = 0.0;
  std::string reason;
  std::string message() const;
};

bool validate(const FaultConfig& config, FaultError* error);

class FaultInjector : public FrameSink {
 public:
  /// `config` must pass validate(); `downstream` must outlive the injector.
  FaultInjector(const FaultConfig& config, FrameSink& downstream);

  /// Starts the fault clock at `time_s` (else the first frame or poll does).
  void start(double time_s);
  /// A frame from the plant, stamped with its send time.
  void send(const drivers::CanFrame& frame) override;
  /// Releases held frames and flood frames due by `time_s`, in time order.
  void poll(double time_s);
  /// Releases everything still held (at exit), stamped with its release time.
  void flush();

  const FaultCounters& counters() const { return counters_; }
  const FaultConfig& config() const { return config_; }

 private:
  struct Held {
    std::int64_t release_ns;
    std::uint64_t sequence;  ///< keeps frames with one release time in send order
    drivers::CanFrame frame;
    bool corrupted;
  };

  // Inside, times are integer [ns] like the frames' stamps: a double of Unix
  // seconds resolves only ~0.24 us, and a frame passed on untouched must keep
  // its stamp to the nanosecond.
  void ensure_started(std::int64_t time_ns);
  bool lose(std::int64_t time_ns);
  bool corrupt(drivers::CanFrame& frame, std::int64_t time_ns);
  /// True when `time_ns` is inside [from_s, until_s) since the start.
  bool in_window(std::int64_t time_ns, double from_s, double until_s) const;
  std::int64_t release_time(std::int64_t time_ns);
  bool in_stall(std::int64_t time_ns) const;
  void hold(const drivers::CanFrame& frame, std::int64_t release_ns, bool corrupted);
  void release_until(std::int64_t time_ns, bool everything);
  std::int64_t next_flood_ns();
  void send_flood(std::int64_t time_ns);
  void deliver(drivers::CanFrame frame, std::int64_t time_ns, bool corrupted);
  double uniform() { return uniform_(rng_); }

  FaultConfig config_;
  FrameSink& downstream_;
  std::vector<Held> held_;  ///< a min-heap on (release_s, sequence), capacity max_pending
  FaultCounters counters_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::int64_t start_ns_ = 0;
  std::int64_t stall_start_ns_ = 0;
  std::int64_t stall_end_ns_ = 0;
  bool started_ = false;
  std::uint64_t sequence_ = 0;
  std::uint32_t burst_left_ = 0;
  std::uint64_t flood_ticks_ = 0;
  double flood_period_ns_ = 0.0;
  bool corrupt_dlc_next_ = true;
};

}  // namespace wtim::plant
