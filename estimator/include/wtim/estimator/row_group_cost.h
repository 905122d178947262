// Several rows' costs as one Ceres residual block.
//
// Each row of a fit has its own latent sinkage, so a problem of n rows had n
// residual blocks and n parameter blocks.  Ceres' bookkeeping per block (the
// residual and parameter block objects, the program's copies, the block
// structure of the Jacobian) was 1.1 kB per row at 10^5 rows, more than the
// issue's whole budget of 1 kB (issue 14, item 10; measured with a bare
// problem of the same shape).  A block of kRowsPerBlock rows, with their
// sinkages as one parameter block, divides that bookkeeping among them:
// 0.66 kB per row at 4.  The rows are still evaluated one by one, by their own
// cost functions, so residuals and Jacobians are those of the rows; the
// Jacobian in the sinkages is block diagonal within the group, and Ceres'
// Schur elimination (DENSE_SCHUR) eliminates the group's sinkages together.
#pragma once

#include <array>
#include <memory>

#include <ceres/cost_function.h>

#include "wtim/estimator/sample_cost.h"

namespace wtim::estimator {

class RowGroupCost : public ceres::CostFunction {
 public:
  /// Rows per block: the bookkeeping per row was 1120 B at 1, 772 at 2, 657
  /// at 4 and 721 at 8 (the larger blocks' dense sinkage Jacobian grows).
  static constexpr int kRowsPerBlock = 4;

  /// `rows` (1..kRowsPerBlock) costs, each with blocks (theta of
  /// `free_count`, one sinkage) and kSampleResiduals residuals; owned.
  RowGroupCost(std::array<std::unique_ptr<ceres::CostFunction>, kRowsPerBlock> rows, int count, int free_count);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  std::array<std::unique_ptr<ceres::CostFunction>, kRowsPerBlock> rows_;
  int count_;
  int free_count_;
};

}  // namespace wtim::estimator
