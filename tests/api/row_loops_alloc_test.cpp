// Model.solve releases the GIL and promises no allocation per row: the row
// loop, after a warm-up, allocates nothing over 10^3 rows of both modes.
#include <gtest/gtest.h>

#include <vector>

#include "allocation_hook.h"
#include "wtim/api/row_loops.h"
#include "wtim/config/model_config.h"

namespace wtim::api {
namespace {

TEST(RowLoopsAllocation, EvaluateAndSolveAllocateNothingPerRow) {
  const ModelConfig m = load_model_config(std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml");
  constexpr std::size_t kRows = 1000;
  std::vector<double> load(kRows), sinkage(kRows), slip(kRows), angle(kRows), values(kRows * kWheelRecordFields.size());
  std::vector<Status> status(kRows);
  for (std::size_t i = 0; i < kRows; ++i) {
    load[i] = 30.0 + 0.07 * static_cast<double>(i);
    sinkage[i] = 0.002 + 1e-5 * static_cast<double>(i);
    slip[i] = -0.8 + 1.6 * static_cast<double>(i % 17) / 16.0;
    angle[i] = static_cast<double>(i % 5) * 4.0;
  }
  const RowOutputs out{values.data(), status.data()};
  const auto both = [&] {
    return evaluate_rows(m, RowMode::kAtLoad, {load.data(), slip.data(), angle.data(), kRows}, out) +
           evaluate_rows(m, RowMode::kAtSinkage, {sinkage.data(), slip.data(), angle.data(), kRows}, out);
  };
  ASSERT_EQ(both(), 2 * kRows);  // warm-up
  long allocations = 0;
  {
    test::CountAllocations guard;
    both();
    allocations = guard.count();
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace wtim::api
