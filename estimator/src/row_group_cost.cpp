#include "wtim/estimator/row_group_cost.h"

#include <algorithm>
#include <utility>

namespace wtim::estimator {

RowGroupCost::RowGroupCost(std::array<std::unique_ptr<ceres::CostFunction>, kRowsPerBlock> rows, int count,
                           int free_count)
    : rows_(std::move(rows)), count_(count), free_count_(free_count) {
  set_num_residuals(count * kSampleResiduals);
  mutable_parameter_block_sizes()->push_back(free_count);
  mutable_parameter_block_sizes()->push_back(count);
}

bool RowGroupCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const bool want_theta = jacobians != nullptr && jacobians[0] != nullptr;
  const bool want_sinkage = jacobians != nullptr && jacobians[1] != nullptr;
  // d residual / d sinkage, row-major (count * kSampleResiduals) x count:
  // row j's column is its own sinkage, the others are zero.
  if (want_sinkage) std::fill_n(jacobians[1], count_ * kSampleResiduals * count_, 0.0);
  for (int j = 0; j < count_; ++j) {
    const double* blocks[2] = {parameters[0], parameters[1] + j};
    std::array<double, kSampleResiduals> d_sinkage{};
    double* row_jacobians[2] = {want_theta ? jacobians[0] + j * kSampleResiduals * free_count_ : nullptr,
                                want_sinkage ? d_sinkage.data() : nullptr};
    if (!rows_[static_cast<std::size_t>(j)]->Evaluate(blocks, residuals + j * kSampleResiduals,
                                                       jacobians != nullptr ? row_jacobians : nullptr)) {
      return false;  // as one row's own block would: Ceres rejects the step
    }
    if (!want_sinkage) continue;
    for (int i = 0; i < kSampleResiduals; ++i) jacobians[1][(j * kSampleResiduals + i) * count_ + j] = d_sinkage[static_cast<std::size_t>(i)];
  }
  return true;
}

}  // namespace wtim::estimator
