#include "wtim/estimator/joint_theta_cost.h"

#include <algorithm>
#include <utility>

namespace wtim::estimator {

JointThetaCost::JointThetaCost(std::unique_ptr<ceres::CostFunction> inner, std::vector<Slot> slots, int shared_size,
                               int own_size)
    : inner_(std::move(inner)),
      slots_(std::move(slots)),
      shared_size_(shared_size),
      own_size_(own_size),
      first_passed_(own_size > 0 ? 2 : 1) {
  set_num_residuals(inner_->num_residuals());
  mutable_parameter_block_sizes()->push_back(shared_size);
  if (own_size > 0) mutable_parameter_block_sizes()->push_back(own_size);
  const std::vector<int>& inner_sizes = inner_->parameter_block_sizes();
  for (std::size_t b = 1; b < inner_sizes.size(); ++b) mutable_parameter_block_sizes()->push_back(inner_sizes[b]);
}

bool JointThetaCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const auto k = static_cast<int>(slots_.size());
  std::vector<double> theta(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    const Slot& s = slots_[static_cast<std::size_t>(i)];
    theta[static_cast<std::size_t>(i)] = parameters[s.shared ? 0 : 1][s.index];
  }
  const std::size_t blocks = inner_->parameter_block_sizes().size();
  std::vector<const double*> inner_parameters(blocks);
  inner_parameters[0] = theta.data();
  for (std::size_t b = 1; b < blocks; ++b) inner_parameters[b] = parameters[static_cast<std::size_t>(first_passed_) + b - 1];
  if (jacobians == nullptr) return inner_->Evaluate(inner_parameters.data(), residuals, nullptr);

  const bool want_theta = jacobians[0] != nullptr || (own_size_ > 0 && jacobians[1] != nullptr);
  const int rows = num_residuals();
  std::vector<double> d_theta(want_theta ? static_cast<std::size_t>(rows * k) : 0);  // row-major rows x k
  std::vector<double*> inner_jacobians(blocks);
  inner_jacobians[0] = want_theta ? d_theta.data() : nullptr;
  for (std::size_t b = 1; b < blocks; ++b) inner_jacobians[b] = jacobians[static_cast<std::size_t>(first_passed_) + b - 1];
  if (!inner_->Evaluate(inner_parameters.data(), residuals, inner_jacobians.data())) return false;
  if (!want_theta) return true;
  double* targets[2] = {jacobians[0], own_size_ > 0 ? jacobians[1] : nullptr};
  const int widths[2] = {shared_size_, own_size_};
  for (int b = 0; b < 2; ++b) {
    if (targets[b] != nullptr) std::fill_n(targets[b], rows * widths[b], 0.0);
  }
  for (int i = 0; i < k; ++i) {
    const Slot& s = slots_[static_cast<std::size_t>(i)];
    const int b = s.shared ? 0 : 1;
    if (targets[b] == nullptr) continue;
    for (int r = 0; r < rows; ++r) targets[b][r * widths[b] + s.index] += d_theta[static_cast<std::size_t>(r * k + i)];
  }
  return true;
}

}  // namespace wtim::estimator
