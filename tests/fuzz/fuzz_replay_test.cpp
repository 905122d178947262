// Replays the kept fuzz inputs (corpus/<target>/*: seeds and every crash
// found, kept as regressions) and a deterministic batch of random and mutated
// inputs through the fuzz targets in the normal build.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "fuzz_targets.hpp"

namespace wtim::fuzz {
namespace {

using Target = int (*)(const std::uint8_t*, std::size_t);

struct Case {
  const char* name;
  Target target;
  int mutations = 20000;                     ///< a whole solve per input gets fewer
  const char* root = WTIM_FUZZ_CORPUS_DIR;  ///< corpus/ or corpus_solves/
};

const Case kCases[] = {{"odrive", odrive},
                       {"cia402", cia402},
                       {"candump_line", candump_line},
                       {"raw_frame", raw_frame},
                       {"model_config", model_config},
                       {"measurement_csv", measurement_csv},
                       {"lcm_log", lcm_log},
                       {"whole_fit", whole_fit, 2000, WTIM_FUZZ_SOLVE_CORPUS_DIR},
                       {"soil_tests", soil_tests, 3000, WTIM_FUZZ_SOLVE_CORPUS_DIR}};

std::vector<std::vector<std::uint8_t>> corpus(const Case& c) {
  std::vector<std::vector<std::uint8_t>> inputs;
  const std::filesystem::path dir = std::filesystem::path(c.root) / c.name;
  if (!std::filesystem::is_directory(dir)) return inputs;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    inputs.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  return inputs;
}

class FuzzReplay : public ::testing::TestWithParam<Case> {};

TEST_P(FuzzReplay, KeptInputsKeepTheParsersPromises) {
  const auto inputs = corpus(GetParam());
  ASSERT_FALSE(inputs.empty()) << "no seeds in corpus/" << GetParam().name;
  for (const auto& input : inputs) GetParam().target(input.data(), input.size());
}

// Mutations of the seeds (byte flips, truncations, insertions), seeded, so
// that the normal build explores around every kept input too.
TEST_P(FuzzReplay, SeededMutationsKeepTheParsersPromises) {
  std::mt19937 rng(777);
  const auto seeds = corpus(GetParam());
  ASSERT_FALSE(seeds.empty());
  for (int i = 0; i < GetParam().mutations; ++i) {
    std::vector<std::uint8_t> input = seeds[rng() % seeds.size()];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const unsigned op = rng() % 3;
      if (op == 0 && !input.empty()) input[rng() % input.size()] ^= static_cast<std::uint8_t>(1U << (rng() % 8));
      if (op == 1 && !input.empty()) input.resize(rng() % input.size());
      if (op == 2) input.insert(input.begin() + static_cast<long>(rng() % (input.size() + 1)), static_cast<std::uint8_t>(rng()));
    }
    GetParam().target(input.data(), input.size());
  }
}

// Every kept corpus is replayed: a folder without a target here (a target
// added to the fuzz build but not to kCases) would never run in this build.
TEST(FuzzCorpus, EveryCorpusFolderHasItsTarget) {
  for (const char* root : {WTIM_FUZZ_CORPUS_DIR, WTIM_FUZZ_SOLVE_CORPUS_DIR}) {
    for (const auto& entry : std::filesystem::directory_iterator(root)) {
      const std::string name = entry.path().filename().string();
      const bool known = std::any_of(std::begin(kCases), std::end(kCases), [&](const Case& c) {
        return name == c.name && std::string(root) == c.root;
      });
      EXPECT_TRUE(known) << root << "/" << name << " has no target in kCases";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Parsers, FuzzReplay, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace wtim::fuzz
