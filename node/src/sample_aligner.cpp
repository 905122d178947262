#include "wtim/node/sample_aligner.h"

namespace wtim::node {

bool SampleAligner::push(const drivers::WheelMeasurement& m, drivers::WheelMeasurement* overflow) {
  const bool full = size_ == kCapacity;
  if (full) {
    pop(overflow);
    ++overflows_;
  }
  ring_[(head_ + size_) % kCapacity] = m;
  ++size_;
  return full;
}

bool SampleAligner::pop_ready(double newest_input_s, double now_s, double wait_s,
                              drivers::WheelMeasurement* out) {
  if (size_ == 0) return false;
  const drivers::WheelMeasurement& m = ring_[head_];
  if (newest_input_s < m.time_s && now_s - m.time_s < wait_s) return false;
  return pop(out);
}

bool SampleAligner::pop(drivers::WheelMeasurement* out) {
  if (size_ == 0) return false;
  *out = ring_[head_];
  head_ = (head_ + 1) % kCapacity;
  --size_;
  return true;
}

}  // namespace wtim::node
