// A dataset's cost inside a joint fit (joint_fit.h): the wrapped cost takes
// theta, the dataset's free parameters, as its first block; here theta is
// assembled from the parameters all datasets share and the dataset's own,
// and theta's Jacobian is split back onto the two.  The wrapped cost's other
// blocks (the sinkages) pass through unchanged.
#pragma once

#include <memory>
#include <vector>

#include <ceres/cost_function.h>

namespace wtim::estimator {

class JointThetaCost : public ceres::CostFunction {
 public:
  /// Where entry i of the wrapped cost's theta lives.
  struct Slot {
    bool shared = true;  ///< in the shared block, else in the dataset's own
    int index = 0;       ///< within that block
  };

  /// Blocks: shared (shared_size), own (own_size; absent when 0), then the
  /// wrapped cost's blocks after its first.  `slots` has one entry per
  /// entry of the wrapped cost's first block.
  JointThetaCost(std::unique_ptr<ceres::CostFunction> inner, std::vector<Slot> slots, int shared_size, int own_size);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  std::vector<Slot> slots_;
  int shared_size_;
  int own_size_;
  int first_passed_;  ///< index of the first passed-through block among ours
};

}  // namespace wtim::estimator
