#include "wtim/estimator/jacobian_memo.h"

#include <algorithm>

namespace wtim::estimator {

namespace {
const ResidualWhitening kInactive{};
}

bool JacobianMemo::matches(const double* theta_in, int k, double sinkage_in,
                           const std::array<double, kNumChannels>& sigma_in,
                           const ResidualWhitening* whitening_in) const {
  // Exact equality on purpose: only a bit-identical point may reuse the Jacobian.
  return valid && free_count == k && sinkage_m == sinkage_in && sigma == sigma_in &&
         whitening == (whitening_in != nullptr ? *whitening_in : kInactive) &&
         std::equal(theta_in, theta_in + k, theta.begin());
}

MemoisedSampleCost::MemoisedSampleCost(ceres::CostFunction* inner, int free_count, const FitSample& sample,
                                       const ResidualWhitening* whitening, JacobianMemo* memo)
    : inner_(inner), free_count_(free_count), sigma_(sample.sigma), whitening_(whitening), memo_(memo) {
  set_num_residuals(inner->num_residuals());
  *mutable_parameter_block_sizes() = inner->parameter_block_sizes();
}

MemoisedSampleCost::~MemoisedSampleCost() { delete inner_; }

void MemoisedSampleCost::copy_out(double* residuals, double** jacobians) const {
  std::copy(memo_->residual.begin(), memo_->residual.end(), residuals);
  if (jacobians == nullptr) return;
  if (jacobians[0] != nullptr) {
    std::copy_n(memo_->jacobian_theta.begin(), kSampleResiduals * free_count_, jacobians[0]);
  }
  if (jacobians[1] != nullptr) std::copy(memo_->jacobian_sinkage.begin(), memo_->jacobian_sinkage.end(), jacobians[1]);
}

bool MemoisedSampleCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (memo_->matches(parameters[0], free_count_, parameters[1][0], sigma_, whitening_)) {
    copy_out(residuals, jacobians);
    return true;
  }
  if (jacobians == nullptr) return inner_->Evaluate(parameters, residuals, nullptr);
  memo_->invalidate();
  double* own[2] = {memo_->jacobian_theta.data(), memo_->jacobian_sinkage.data()};
  if (!inner_->Evaluate(parameters, memo_->residual.data(), own)) return false;
  memo_->free_count = free_count_;
  std::copy_n(parameters[0], free_count_, memo_->theta.begin());
  memo_->sinkage_m = parameters[1][0];
  memo_->sigma = sigma_;
  memo_->whitening = whitening_ != nullptr ? *whitening_ : kInactive;
  memo_->valid = true;
  copy_out(residuals, jacobians);
  return true;
}

ceres::CostFunction* make_window_cost(const FitModel& m, const FitSample& sample, JacobianMemo* memo,
                                      const ResidualWhitening* whitening) {
  ceres::CostFunction* cost = make_sample_cost(m.params, m.options, m.free, sample, m.residual, whitening);
  if (memo == nullptr) return cost;
  return new MemoisedSampleCost(cost, m.free.size(), sample, whitening, memo);
}

}  // namespace wtim::estimator
