// The malloc probe's test subject (tests/hil/alloc_probe_test.cpp): the main
// thread allocates, then a thread allocates before it takes the probe's
// name, then argv[1] times after it (via new, malloc, calloc, realloc and
// posix_memalign in turn).  Only those last ones are the probe's to count.
#include <pthread.h>

#include <cstdlib>
#include <thread>
#include <vector>

namespace {

constexpr int kUncounted = 100;  ///< allocations outside the watched stretch

// Every pointer goes through a volatile: the compiler may not elide the pair.
void* volatile g_sink = nullptr;

void allocate(int i) {
  switch (i % 5) {
    case 0:
      g_sink = ::operator new(48);
      ::operator delete(g_sink);
      return;
    case 1: g_sink = std::malloc(32); break;
    case 2: g_sink = std::calloc(4, 8); break;
    case 3: g_sink = std::realloc(nullptr, 24); break;
    default: {
      void* p = nullptr;
      if (posix_memalign(&p, 64, 128) == 0) g_sink = p;
    }
  }
  std::free(g_sink);
}

}  // namespace

int main(int argc, char** argv) {
  const int counted = argc > 1 ? std::atoi(argv[1]) : 0;
  const char* name = argc > 2 ? argv[2] : "wtim-can-rx";
  for (int i = 0; i < kUncounted; ++i) allocate(i);
  std::thread t([&] {
    for (int i = 0; i < kUncounted; ++i) allocate(i);
    pthread_setname_np(pthread_self(), name);
    for (int i = 0; i < counted; ++i) allocate(i);
  });
  t.join();
  std::vector<int> after(1000);  // the main thread again
  return after.size() == 1000 ? 0 : 1;
}
