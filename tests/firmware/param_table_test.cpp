// The one parameter table (params.h, kParamInfo; effects' kParams): every row
// is complete and consistent, so that validation, the fit, the lab and the
// LCM ids can rely on it without checks of their own.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "wtim/channels.h"
#include "wtim/params.h"

namespace wtim {
namespace {

TEST(ParamTable, EveryRowIsCompleteAndConsistent) {
  std::set<std::string> paths;
  for (int i = 0; i < kNumParams; ++i) {
    const ParamInfo& info = kParamInfo[static_cast<std::size_t>(i)];
    const std::string path = info.path;
    EXPECT_EQ(static_cast<int>(info.id), i) << path;
    EXPECT_TRUE(paths.insert(path).second) << "duplicate " << path;
    EXPECT_FALSE(std::string(info.unit).empty()) << path;
    EXPECT_GT(info.config_to_si, 0.0) << path;
    EXPECT_LT(info.bounds.lower, info.bounds.upper) << path;
    EXPECT_LT(info.plausible.lower, info.plausible.upper) << path;
    EXPECT_TRUE(info.bounds.contains(info.plausible.lower) && info.bounds.contains(info.plausible.upper))
        << path << ": the plausible range lies inside the bounds";
    EXPECT_GT(info.prior.floor_si, 0.0) << path;
    EXPECT_GE(info.prior.relative, 0.0) << path;
    Param found;
    ASSERT_TRUE(find_param(info.path, &found)) << path;
    EXPECT_EQ(found, info.id);
  }
}

TEST(ParamTable, AKeyInDegreesConvertsToRadians) {
  for (const ParamInfo& info : kParamInfo) {
    const std::string path = info.path;
    const bool deg = path.size() > 4 && path.compare(path.size() - 4, 4, "_deg") == 0;
    EXPECT_EQ(deg, std::string(info.unit) == "deg") << path;
    EXPECT_EQ(deg, info.config_to_si == kDegToRad) << path;
  }
  EXPECT_STREQ(param_info(Param::kFrictionAngle).unit, "deg");
  EXPECT_STREQ(param_info(effect_param<RimFriction>(0)).unit, "deg");
}

TEST(ParamTable, AccuracyTargetsAreTheEstimatorsBars) {
  // phi 1.5 deg, K 15 %, c the larger of 0.3 kPa and 30 %, each as 2 sigma.
  const ParamInfo& c = param_info(Param::kCohesion);
  EXPECT_DOUBLE_EQ(c.accuracy.two_sigma_at(200.0), 300.0) << "sand: the absolute floor";
  EXPECT_DOUBLE_EQ(c.accuracy.two_sigma_at(10000.0), 3000.0) << "clay: 30 %";
  EXPECT_DOUBLE_EQ(param_info(Param::kFrictionAngle).accuracy.two_sigma_at(0.6), 1.5 * kDegToRad);
  EXPECT_DOUBLE_EQ(param_info(Param::kShearModulus).accuracy.two_sigma_at(0.02), 0.15 * 0.02);
  EXPECT_FALSE(param_info(Param::kRadius).accuracy.stated());
}

TEST(ParamTable, ThePriorWidensWithTheValueAboveItsFloor) {
  const PriorWidth& c = param_info(Param::kCohesion).prior;
  EXPECT_DOUBLE_EQ(c.sigma_at(100.0), 2000.0);
  EXPECT_DOUBLE_EQ(c.sigma_at(-5000.0), 5000.0);
  EXPECT_DOUBLE_EQ(param_info(Param::kFrictionAngle).prior.sigma_at(0.7), 10.0 * kDegToRad) << "fixed width";
}

TEST(ChannelTable, RowsAreInChannelOrderWithTheirColumns) {
  for (int i = 0; i < kNumChannels; ++i) {
    const ChannelInfo& ch = kChannelInfo[static_cast<std::size_t>(i)];
    EXPECT_EQ(static_cast<int>(ch.id), i);
    const std::string column = ch.column, std_column = ch.std_column;
    EXPECT_GT(ch.default_max_abs, 0.0) << column;
    // "drawbar_N" and "drawbar_std_N": the sigma column names the channel and its unit.
    const std::string stem = column.substr(0, column.find('_'));
    EXPECT_EQ(std_column, stem + "_std" + column.substr(column.find('_'))) << column;
  }
}

}  // namespace
}  // namespace wtim
