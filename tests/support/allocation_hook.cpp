// Replaces malloc, calloc, realloc and the global operator new, forwarding to
// glibc's own allocator and counting while a CountAllocations is alive.
#include "allocation_hook.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <unistd.h>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

namespace {
std::atomic<bool> g_counting{false};
std::atomic<bool> g_abort{false};
std::atomic<long> g_allocations{0};
void note() {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (g_abort.load(std::memory_order_relaxed)) {
    // write(2), not stdio: stdio may allocate, and we are inside malloc.
    static const char kMessage[] = "allocation inside a guarded scope: aborting at its stack\n";
    const ssize_t written = write(2, kMessage, sizeof kMessage - 1);
    static_cast<void>(written);
    std::abort();
  }
}
bool abort_from_environment() {
  const char* v = std::getenv("WTIM_ALLOC_ABORT");
  return v != nullptr && std::strcmp(v, "1") == 0;
}
}  // namespace

extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void* operator new(std::size_t n) {
  note();
  void* p = __libc_malloc(n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return __libc_malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& tag) noexcept { return operator new(n, tag); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace wtim::test {

CountAllocations::CountAllocations(OnAllocation mode) {
  g_allocations = 0;
  g_abort = mode == OnAllocation::kAbort || abort_from_environment();
  g_counting = true;
}
CountAllocations::~CountAllocations() {
  g_counting = false;
  g_abort = false;
}
long CountAllocations::count() const { return g_allocations.load(); }

}  // namespace wtim::test
