// A malloc hook for a whole process, loaded with LD_PRELOAD: it counts the
// heap allocations of one thread, the one that names itself
// $WTIM_ALLOC_PROBE_THREAD (pthread_setname_np), from the moment it does, and
// writes the count as JSON to $WTIM_ALLOC_PROBE_OUT when the process exits.
// HIL scenario 5 (issue 5) runs the real wtim-node under it, so that the CAN
// reader thread's allocation-freedom is shown in the HIL run itself, not only
// in a unit test (tests/node/alloc).
//
// Hand-written because no Debian library counts one thread's allocations in
// another program: heaptrack and valgrind's massif record everything (and
// under emulation far too slowly), and glibc's malloc hooks are gone.
//
// Rules that keep it safe inside malloc: allocation goes straight to glibc's
// __libc_* entry points (dlsym of malloc would recurse), the thread flag is
// initial-exec TLS (no __tls_get_addr, which may allocate), and the report is
// written with snprintf into a stack buffer and write(2).
#include <dlfcn.h>
#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);

namespace {

constexpr const char* kDefaultThread = "wtim-can-rx";

__attribute__((tls_model("initial-exec"))) thread_local bool t_watched = false;
std::atomic<long> g_allocations{0};      ///< by the watched thread, after it was named
std::atomic<long> g_first_size{-1};      ///< [bytes] of its first allocation, -1 if none
std::atomic<int> g_threads_watched{0};   ///< threads that took the name

void note(std::size_t size) {
  if (!t_watched) return;
  long none = -1;
  g_first_size.compare_exchange_strong(none, static_cast<long>(size), std::memory_order_relaxed);
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}

const char* watched_name() {
  const char* name = std::getenv("WTIM_ALLOC_PROBE_THREAD");
  return name != nullptr && *name != '\0' ? name : kDefaultThread;
}

using SetName = int (*)(pthread_t, const char*);

/// glibc's own pthread_setname_np, found once.
SetName real_setname() {
  static SetName real = reinterpret_cast<SetName>(dlsym(RTLD_NEXT, "pthread_setname_np"));
  return real;
}

void write_report() {
  const char* path = std::getenv("WTIM_ALLOC_PROBE_OUT");
  if (path == nullptr || *path == '\0') return;
  char text[256];
  const int n = std::snprintf(text, sizeof text,
                              "{\"thread\": \"%s\", \"threads_watched\": %d, \"allocations\": %ld, "
                              "\"first_allocation_bytes\": %ld}\n",
                              watched_name(), g_threads_watched.load(), g_allocations.load(), g_first_size.load());
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return;
  (void)!::write(fd, text, static_cast<std::size_t>(n));
  ::close(fd);
}

__attribute__((destructor)) void at_exit() { write_report(); }

}  // namespace

extern "C" {

int pthread_setname_np(pthread_t thread, const char* name) {
  if (pthread_equal(thread, pthread_self()) && std::strcmp(name, watched_name()) == 0) {
    t_watched = true;
    g_threads_watched.fetch_add(1, std::memory_order_relaxed);
  }
  const SetName real = real_setname();
  return real != nullptr ? real(thread, name) : ENOSYS;
}

void* malloc(std::size_t n) {
  note(n);
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t size) {
  note(count * size);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t n) {
  note(n);
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  note(n);
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  note(n);
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  note(n);
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

}  // extern "C"
