// A global malloc / operator new hook for allocation tests, in the manner of
// Drake's LimitMalloc: link `wtim_test_allocation_hook` into the test, then
// count inside a scope.  Left out of sanitizer builds, which own malloc.
#pragma once

namespace wtim::test {

/// What a guard does at the first allocation it sees.
enum class OnAllocation {
  kCount,  ///< count it (the test then compares count() with 0)
  /// abort() at once, inside the allocation, so that a debugger or the core
  /// stops at the culprit's stack (as Drake's LimitMalloc with a limit of 0).
  kAbort,
};

/// Counts every heap allocation made while it is alive (not thread-safe
/// across guards: one at a time).  WTIM_ALLOC_ABORT=1 in the environment
/// makes every guard abort on its first allocation, to find one that a
/// counting test reported:
///   WTIM_ALLOC_ABORT=1 gdb -ex run --args build/bin/drivers_alloc_test
class CountAllocations {
 public:
  explicit CountAllocations(OnAllocation mode = OnAllocation::kCount);
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;
  long count() const;
};

}  // namespace wtim::test
