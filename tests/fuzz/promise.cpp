#include "promise.hpp"

#include <cstdio>
#include <cstdlib>

namespace wtim::fuzz {

void broken(const char* promise, const char* file, int line, const std::uint8_t* data, std::size_t size) {
  std::fprintf(stderr, "%s:%d: broken promise: %s\ninput (%zu bytes):", file, line, promise, size);
  for (std::size_t i = 0; i < size; ++i) std::fprintf(stderr, " %02x", data[i]);
  std::fprintf(stderr, "\n");
  std::abort();
}

}  // namespace wtim::fuzz
