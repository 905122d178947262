// How a fuzz target reports a broken promise: the promise, the line and the
// input in hex (so that a failure in the replay test can be kept as a
// regression file), then std::abort().
#pragma once

#include <cstddef>
#include <cstdint>

namespace wtim::fuzz {

[[noreturn]] void broken(const char* promise, const char* file, int line, const std::uint8_t* data, std::size_t size);

}  // namespace wtim::fuzz

/// Inside a target whose input is `data`, `size`.
#define WTIM_FUZZ_REQUIRE(promise)                                                 \
  do {                                                                             \
    if (!(promise)) ::wtim::fuzz::broken(#promise, __FILE__, __LINE__, data, size); \
  } while (false)
