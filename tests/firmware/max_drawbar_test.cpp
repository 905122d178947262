// find_max_drawbar (firmware_lib/include/wtim/max_drawbar.h), by its
// properties: nothing it was not shown beats it, it lands on the range's end
// when DP only rises, and it refuses a range it cannot search.
#include <gtest/gtest.h>

#include "paper_cases.h"
#include "wtim/max_drawbar.h"

namespace wtim {
namespace {

constexpr double kLoad_N = 64.68;  // paper Table IV, wheel A
constexpr double kNearSlip = 1e-3;  ///< a probe either side of the optimum, 100x the search's tolerance

double drawbar_N(const ModelConfig& c, double slip) {
  EquilibriumResult eq;
  EXPECT_TRUE(solve_equilibrium(c.params, c.options, kLoad_N, slip, 0.0, EquilibriumSettings{}, &eq).ok());
  return eq.output.wrench.force_N.x();
}

TEST(MaxDrawbar, NoSlipNearOrOnAFineGridBeatsIt) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  DrawbarPeak peak;
  ASSERT_TRUE(find_max_drawbar(c.params, c.options, kLoad_N, 0.0, 1.0, 0.0, MaxDrawbarSearch{}, &peak).ok());
  ASSERT_FALSE(peak.at_range_edge);
  EXPECT_GT(peak.slip, 0.0);
  EXPECT_LT(peak.slip, 1.0);
  EXPECT_DOUBLE_EQ(peak.drawbar_N, drawbar_N(c, peak.slip));
  EXPECT_GE(peak.drawbar_N, drawbar_N(c, peak.slip - kNearSlip));
  EXPECT_GE(peak.drawbar_N, drawbar_N(c, peak.slip + kNearSlip));
  for (int i = 0; i <= 200; ++i) EXPECT_GE(peak.drawbar_N, drawbar_N(c, i / 200.0)) << "slip " << i / 200.0;
}

TEST(MaxDrawbar, ARisingDrawbarEndsAtTheRangesEnd) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  DrawbarPeak peak;
  ASSERT_TRUE(find_max_drawbar(c.params, c.options, kLoad_N, 0.0, 0.1, 0.0, MaxDrawbarSearch{}, &peak).ok());
  EXPECT_TRUE(peak.at_range_edge);
  EXPECT_DOUBLE_EQ(peak.slip, 0.1);
}

TEST(MaxDrawbar, RefusesARangeOrGridItCannotSearch) {
  const ModelConfig c = test::paper_config("table4_fjs1_wheel_a.toml");
  DrawbarPeak peak;
  EXPECT_EQ(find_max_drawbar(c.params, c.options, kLoad_N, 0.5, 0.5, 0.0, MaxDrawbarSearch{}, &peak).code,
            StatusCode::kInvalidInput);
  MaxDrawbarSearch one_point;
  one_point.grid_points = 1;
  EXPECT_EQ(find_max_drawbar(c.params, c.options, kLoad_N, 0.0, 1.0, 0.0, one_point, &peak).code,
            StatusCode::kInvalidInput);
  EXPECT_EQ(find_max_drawbar(c.params, c.options, -1.0, 0.0, 1.0, 0.0, MaxDrawbarSearch{}, &peak).code,
            StatusCode::kInvalidInput);
}

}  // namespace
}  // namespace wtim
