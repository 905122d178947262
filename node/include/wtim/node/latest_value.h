// The newest value from one writer thread to one reader thread, without a
// lock and without copying on the reader's side: a triple buffer.  The
// writer fills back() and publishes it; the reader takes the newest
// published buffer with update() and reads it until the next update().
// Neither ever waits for the other.  Hand-written because Boost.Lockfree
// has queues, not a latest-value slot, and a queue of 20 kB tables would copy
// each one twice.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace wtim::node {

template <typename T>
class LatestValue {
 public:
  /// The writer's buffer: fill it, then publish().
  T& back() { return buffers_[back_]; }
  void publish() {
    // Swap the back buffer into the middle, marked fresh; take the old middle as the new back.
    const std::uint8_t old = middle_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = old & kIndex;
  }

  /// Takes the newest published value, if there is one since the last call.
  bool update() {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    const std::uint8_t old = middle_.exchange(front_, std::memory_order_acq_rel);
    front_ = old & kIndex;
    has_value_ = true;
    return true;
  }
  /// The reader's current value; meaningful once has_value().
  const T& front() const { return buffers_[front_]; }
  bool has_value() const { return has_value_; }

 private:
  static constexpr std::uint8_t kIndex = 0x3;
  static constexpr std::uint8_t kFresh = 0x4;
  std::array<T, 3> buffers_{};
  std::atomic<std::uint8_t> middle_{1};
  std::uint8_t back_ = 0;   ///< writer's only
  std::uint8_t front_ = 2;  ///< reader's only
  bool has_value_ = false;  ///< reader's only
};

}  // namespace wtim::node
