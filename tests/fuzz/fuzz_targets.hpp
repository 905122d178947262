// One fuzz target per parser of outside input: the CAN decoders (ODrive CAN
// Simple, CiA 402), a candump -L line, a raw socket frame, the model config
// (TOML), the measurement CSV and an LCM log.  Each takes arbitrary bytes, runs the
// parser, and checks its promises (an accepted frame has finite values in
// range, what is read writes and reads back the same, a rejected input is
// counted or named, ...).  A broken promise calls std::abort(), which
// libFuzzer and GoogleTest both see.
//
// The same functions run under libFuzzer (fuzz_main.cpp, clang, -DWTIM_FUZZ=ON)
// and in the normal build, where fuzz_replay_test.cpp feeds them the kept
// corpus/<target>/ inputs: seeds and every crash found, as regressions.
#pragma once

#include <cstddef>
#include <cstdint>

namespace wtim::fuzz {

int odrive(const std::uint8_t* data, std::size_t size);
int cia402(const std::uint8_t* data, std::size_t size);
int candump_line(const std::uint8_t* data, std::size_t size);
int raw_frame(const std::uint8_t* data, std::size_t size);
int model_config(const std::uint8_t* data, std::size_t size);
int measurement_csv(const std::uint8_t* data, std::size_t size);
int lcm_log(const std::uint8_t* data, std::size_t size);
// Whole solves (fit_targets.cpp): slower per input, fewer runs.
int whole_fit(const std::uint8_t* data, std::size_t size);
int soil_tests(const std::uint8_t* data, std::size_t size);

}  // namespace wtim::fuzz
