// Scenario 5's evidence is only as good as its probe: under LD_PRELOAD it
// counts exactly the allocations the named thread makes after naming itself
// (hil_alloc_probe_target), whatever the allocator entry point, and none of
// the other threads'.  Runs on the host; it needs no CAN.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/child_process.hpp"

namespace wtim::hil {
namespace {

constexpr int kGuardMs = 60000;  ///< hang guard, not a timing check

nlohmann::json run_probed(int allocations, const std::string& thread_name, const std::string& watched) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("wtim_alloc_probe_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path out = dir / "probe.json";
  std::filesystem::remove(out);
  ChildProcess p({"env", std::string("LD_PRELOAD=") + WTIM_ALLOC_PROBE_PATH, "WTIM_ALLOC_PROBE_OUT=" + out.string(),
                  "WTIM_ALLOC_PROBE_THREAD=" + watched, WTIM_ALLOC_PROBE_TARGET, std::to_string(allocations),
                  thread_name},
                 dir / "stdout", dir / "stderr");
  EXPECT_EQ(p.wait(kGuardMs), 0);
  std::ifstream in(out);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  std::filesystem::remove_all(dir);
  return j;
}

TEST(AllocProbe, CountsTheNamedThreadAfterItsNamingOnly) {
  for (const int n : {0, 1, 7, 250}) {
    const nlohmann::json j = run_probed(n, "wtim-can-rx", "wtim-can-rx");
    ASSERT_FALSE(j.is_discarded()) << "no probe report";
    EXPECT_EQ(j["threads_watched"], 1);
    EXPECT_EQ(j["allocations"], n) << "every entry point (new, malloc, calloc, realloc, posix_memalign) counts once";
    if (n > 0) {
      EXPECT_GT(j["first_allocation_bytes"].get<long>(), 0);
    }
  }
}

TEST(AllocProbe, AThreadOfAnotherNameIsNotWatched) {
  const nlohmann::json j = run_probed(50, "someone-else", "wtim-can-rx");
  ASSERT_FALSE(j.is_discarded());
  EXPECT_EQ(j["threads_watched"], 0);
  EXPECT_EQ(j["allocations"], 0);
}

}  // namespace
}  // namespace wtim::hil
