// The console line's words: flags decoded bit by bit, classes by name.
#include <gtest/gtest.h>

#include "wtim/node/console.h"
#include "wtim/soil_estimate_t.hpp"

namespace wtim::node {
namespace {

TEST(Console, FlagsReadAsWordsInBitOrder) {
  EXPECT_EQ(describe_quality_flags(0), "none");
  EXPECT_EQ(describe_quality_flags(soil_estimate_t::QUALITY_CONVERGED | soil_estimate_t::QUALITY_WHEEL_DISAGREES),
            "converged, wheel disagrees");
  EXPECT_EQ(describe_quality_flags(soil_estimate_t::QUALITY_STALE_INPUT | 1 << 9), "stale input, bit 9");
}

TEST(Console, TheDisagreeingWheelsAreNamedByTheirIndex) {
  constexpr std::int32_t kDisagrees = soil_estimate_t::QUALITY_WHEEL_DISAGREES;
  EXPECT_EQ(describe_quality_flags(soil_estimate_t::QUALITY_CONVERGED | kDisagrees, 1 << 3), "converged, wheel 3 disagrees");
  EXPECT_EQ(describe_quality_flags(kDisagrees, 1 << 0 | 1 << 2), "wheels 0 and 2 disagree");
  EXPECT_EQ(describe_quality_flags(kDisagrees, 1 << 0 | 1 << 1 | 1 << 3), "wheels 0, 1 and 3 disagree");
  EXPECT_EQ(describe_quality_flags(soil_estimate_t::QUALITY_CONVERGED, 1 << 3), "converged")
      << "a mask without the flag names nothing";
}

TEST(Console, ClassesReadByTheirSoilsTomlId) {
  const ClassNames names(std::string(WTIM_SOURCE_DIR) + "/data/soils.toml");
  EXPECT_EQ(names.of(2), "fjs1");
  EXPECT_EQ(names.of(-1), "unknown");
  EXPECT_EQ(names.of(9999), "9999");
  EXPECT_EQ(ClassNames("/nonexistent/soils.toml").of(2), "2") << "without the library, the number";
}

}  // namespace
}  // namespace wtim::node
