// libFuzzer entry point; WTIM_FUZZ_TARGET names the function in fuzz_targets.hpp.
#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return wtim::fuzz::WTIM_FUZZ_TARGET(data, size);
}
