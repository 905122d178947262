// One fuzz target per decoder.  Each takes arbitrary bytes, runs the decoder,
// and checks the decoder's promises (an accepted frame has finite values in
// range, a parsed line formats and parses back to the same frame, ...).  A
// broken promise calls std::abort(), which libFuzzer and GoogleTest both see.
//
// The same functions run under libFuzzer (fuzz_main.cpp, clang, -DWTIM_FUZZ=ON)
// and in the normal build, where fuzz_replay_test.cpp feeds them the kept
// corpus and regression inputs.
#pragma once

#include <cstddef>
#include <cstdint>

namespace wtim::drivers::fuzz {

int odrive(const std::uint8_t* data, std::size_t size);
int cia402(const std::uint8_t* data, std::size_t size);
int candump_line(const std::uint8_t* data, std::size_t size);
int raw_frame(const std::uint8_t* data, std::size_t size);

}  // namespace wtim::drivers::fuzz
