// The online estimator's window: a ring buffer of fixed capacity.  Memory is
// taken once, in allocate(); push() then overwrites the oldest slot in O(1)
// and never allocates.
#pragma once

#include <cstdint>
#include <vector>

#include "wtim/estimator/fit_sample.h"
#include "wtim/estimator/jacobian_memo.h"

namespace wtim::estimator {

struct WindowSlot {
  FitSample sample;
  double sinkage_m = 0.0;      ///< latent sinkage, warm start of the next solve; 0 = not yet set
  bool outlier = false;        ///< gated by its innovation: kept for change recovery, not solved
  std::uint64_t sequence = 0;  ///< push count at arrival, unique and increasing
  JacobianMemo memo;           ///< its cost's last Jacobian, reused by the next solve
  ResidualWhitening whitening;  ///< its input noise in the residuals, refreshed when stale
};

class SampleWindow {
 public:
  /// The only allocation.  False for capacity < 1.
  bool allocate(int capacity);

  void push(const FitSample& s, std::uint64_t sequence);
  void clear() { size_ = 0; }
  /// Drops every slot older than `sequence`.
  void drop_before(std::uint64_t sequence);

  int size() const { return size_; }
  int capacity() const { return static_cast<int>(slots_.size()); }
  /// 0 is the oldest.
  WindowSlot& at(int i) { return slots_[index(i)]; }
  const WindowSlot& at(int i) const { return slots_[index(i)]; }

 private:
  std::size_t index(int i) const { return static_cast<std::size_t>((head_ + i) % capacity()); }
  std::vector<WindowSlot> slots_;
  int head_ = 0;  ///< slot of the oldest sample
  int size_ = 0;
};

}  // namespace wtim::estimator
