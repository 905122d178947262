#include "wtim/estimator/sample_window.h"

namespace wtim::estimator {

bool SampleWindow::allocate(int capacity) {
  if (capacity < 1) return false;
  slots_.assign(static_cast<std::size_t>(capacity), WindowSlot{});
  head_ = 0;
  size_ = 0;
  return true;
}

void SampleWindow::push(const FitSample& s, std::uint64_t sequence) {
  if (size_ == capacity()) {
    head_ = (head_ + 1) % capacity();  // overwrite the oldest
    --size_;
  }
  WindowSlot& slot = slots_[index(size_)];
  slot.sample = s;
  slot.sinkage_m = 0.0;
  slot.outlier = false;
  slot.sequence = sequence;
  slot.memo.invalidate();
  ++size_;
}

void SampleWindow::drop_before(std::uint64_t sequence) {
  while (size_ > 0 && at(0).sequence < sequence) {
    head_ = (head_ + 1) % capacity();
    --size_;
  }
}

}  // namespace wtim::estimator
