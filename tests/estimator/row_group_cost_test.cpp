// RowGroupCost (row_group_cost.h): a block of rows answers what each row's
// own cost answers, placed where Ceres reads it: residuals in row order, the
// theta Jacobian row by row, and the sinkage Jacobian block diagonal.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include "synthetic_data.h"
#include "wtim/estimator/row_group_cost.h"
#include "wtim/estimator/window_solver.h"

namespace wtim::estimator {
namespace {

constexpr int kFree = 3;
constexpr int kG = RowGroupCost::kRowsPerBlock;

TEST(RowGroupCost, EveryRowAnswersAsItsOwnCostAndTheSinkageJacobianIsBlockDiagonal) {
  const ModelConfig truth = test::paper_config("table4_fjs1_wheel_a.toml");
  test::SyntheticSpec spec;
  spec.loads_N = {50.0, 80.0};
  spec.slips = {0.1, 0.3, 0.5};
  const std::vector<FitSample> samples = test::synthetic_run(truth, spec).samples;
  const FitModel m{truth.params, truth.options, FreeParameters::parse("c,phi,K"), {}};
  const std::array<double, kFree> theta = {900.0, 35.0 * kDegToRad, 0.018};
  for (int count = 1; count <= kG; ++count) {
    std::array<std::unique_ptr<ceres::CostFunction>, kG> rows;
    std::array<double, kG> sinkage{};
    for (int j = 0; j < count; ++j) {
      rows[static_cast<std::size_t>(j)].reset(make_window_cost(m, samples[static_cast<std::size_t>(j)], nullptr, nullptr));
      sinkage[static_cast<std::size_t>(j)] = 0.004 + 0.002 * j;
    }
    const RowGroupCost group(std::move(rows), count, kFree);
    ASSERT_EQ(group.num_residuals(), count * kSampleResiduals);
    std::vector<double> r(static_cast<std::size_t>(count * kSampleResiduals));
    std::vector<double> jt(r.size() * kFree), jh(r.size() * static_cast<std::size_t>(count), -1.0);
    const double* blocks[2] = {theta.data(), sinkage.data()};
    double* jacobians[2] = {jt.data(), jh.data()};
    ASSERT_TRUE(group.Evaluate(blocks, r.data(), jacobians));
    for (int j = 0; j < count; ++j) {
      std::unique_ptr<ceres::CostFunction> own(make_window_cost(m, samples[static_cast<std::size_t>(j)], nullptr, nullptr));
      std::array<double, kSampleResiduals> r1{}, jh1{};
      std::array<double, kSampleResiduals * kFree> jt1{};
      const double* b1[2] = {theta.data(), &sinkage[static_cast<std::size_t>(j)]};
      double* j1[2] = {jt1.data(), jh1.data()};
      ASSERT_TRUE(own->Evaluate(b1, r1.data(), j1));
      for (int i = 0; i < kSampleResiduals; ++i) {
        const auto row = static_cast<std::size_t>(j * kSampleResiduals + i);
        EXPECT_EQ(r[row], r1[static_cast<std::size_t>(i)]) << "count " << count << ", row " << j;
        for (int k = 0; k < kFree; ++k) EXPECT_EQ(jt[row * kFree + static_cast<std::size_t>(k)], jt1[static_cast<std::size_t>(i * kFree + k)]);
        for (int c = 0; c < count; ++c) {
          EXPECT_EQ(jh[row * static_cast<std::size_t>(count) + static_cast<std::size_t>(c)], c == j ? jh1[static_cast<std::size_t>(i)] : 0.0)
              << "row " << j << " against sinkage " << c;
        }
      }
    }
    ASSERT_TRUE(group.Evaluate(blocks, r.data(), nullptr)) << "residuals alone";
  }
}

}  // namespace
}  // namespace wtim::estimator
