// The row loops behind the Python package's Model.evaluate and Model.solve:
// the same numbers as the model called row by row, the first invalid input
// found and named, model outcomes kept per row.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "wtim/api/row_loops.h"
#include "wtim/config/model_config.h"
#include "wtim/equilibrium.h"

namespace wtim::api {
namespace {

constexpr std::size_t kFields = kWheelRecordFields.size();

ModelConfig wheel_a() { return load_model_config(std::string(WTIM_SOURCE_DIR) + "/data/paper/table4_fjs1_wheel_a.toml"); }

struct Rows {
  std::vector<double> first, slip, angle_deg, values;
  std::vector<Status> status;
  explicit Rows(std::vector<double> f, double s = 0.2) : first(std::move(f)) {
    slip.assign(first.size(), s);
    angle_deg.assign(first.size(), 3.0);
    values.assign(first.size() * kFields, 0.0);
    status.resize(first.size());
  }
  std::size_t run(const ModelConfig& m, RowMode mode) {
    return evaluate_rows(m, mode, {first.data(), slip.data(), angle_deg.data(), first.size()},
                         {values.data(), status.data()});
  }
};

TEST(RowLoops, SolveEqualsTheEquilibriumRowByRow) {
  const ModelConfig m = wheel_a();
  Rows rows({40.0, 64.68, 90.0});
  ASSERT_EQ(rows.run(m, RowMode::kAtLoad), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EquilibriumResult eq;
    ASSERT_TRUE(solve_equilibrium(m.params, m.options, rows.first[i], 0.2, 3.0 * kDegToRad, {}, &eq).ok());
    const auto expected = wheel_record_values(eq.output);
    for (std::size_t k = 0; k < kFields; ++k) EXPECT_EQ(rows.values[i * kFields + k], expected[k]) << i << " " << k;
  }
}

TEST(RowLoops, StopsAtTheFirstInvalidInputAndNamesIt) {
  Rows rows({50.0, -3.0, std::nan("")});
  EXPECT_EQ(rows.run(wheel_a(), RowMode::kAtLoad), 1u);
  EXPECT_EQ(rows.status[1].code, StatusCode::kInvalidInput);
  EXPECT_STREQ(rows.status[1].field, "load_N");
  EXPECT_EQ(rows.status[1].value, -3.0);
}

TEST(RowLoops, AModelOutcomeIsTheRowsStatusWithNaNs) {
  Rows rows({50.0, 1e7});
  ASSERT_EQ(rows.run(wheel_a(), RowMode::kAtLoad), 2u);
  EXPECT_TRUE(rows.status[0].ok());
  EXPECT_FALSE(rows.status[1].ok());
  for (std::size_t k = 0; k < kFields; ++k) EXPECT_TRUE(std::isnan(rows.values[kFields + k]));
}

}  // namespace
}  // namespace wtim::api
