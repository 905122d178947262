// The last Jacobian of one sample's cost, kept between solves.
//
// An online update re-solves a window whose samples mostly did not change:
// 190 of 200 were solved last time, at the theta and latent sinkages the new
// solve starts from.  Ceres evaluates the Jacobian at its start point, and
// after every accepted step; the information matrix needs it once more at
// the solution.  With a memo per window slot, the start point's Jacobian of
// the old samples and the information matrix's pass cost a copy instead of a
// pass of Jets over the window (profiled: 4 of the 5 passes of a 3-iteration
// update).  A hit needs the exact same theta, sinkage, noise sigmas and
// whitening (input_noise.h), so a memoised solve is bit-identical to one
// without memo.
#pragma once

#include <array>

#include <ceres/cost_function.h>

#include "wtim/estimator/fit_model.h"
#include "wtim/estimator/input_noise.h"

namespace wtim::estimator {

struct JacobianMemo {
  bool valid = false;
  int free_count = 0;
  std::array<double, kMaxFreeParams> theta{};
  double sinkage_m = 0.0;
  std::array<double, kNumChannels> sigma{};  ///< the sample's resolved noise, part of the residual
  ResidualWhitening whitening;               ///< and its whitening (inactive without input noise)
  std::array<double, kSampleResiduals> residual{};
  std::array<double, kSampleResiduals * kMaxFreeParams> jacobian_theta{};  ///< row-major, kSampleResiduals x free_count
  std::array<double, kSampleResiduals> jacobian_sinkage{};

  /// `whitening_in` null: inactive.
  bool matches(const double* theta_in, int k, double sinkage_in, const std::array<double, kNumChannels>& sigma_in,
               const ResidualWhitening* whitening_in) const;
  void invalidate() { valid = false; }
};

/// Wraps one sample's cost (taking ownership): answers from `memo` when the
/// point and the sample's sigmas are those of the memo, else evaluates and,
/// when Jacobians are asked for, remembers them.
class MemoisedSampleCost final : public ceres::CostFunction {
 public:
  MemoisedSampleCost(ceres::CostFunction* inner, int free_count, const FitSample& sample,
                     const ResidualWhitening* whitening, JacobianMemo* memo);
  ~MemoisedSampleCost() override;
  MemoisedSampleCost(const MemoisedSampleCost&) = delete;
  MemoisedSampleCost& operator=(const MemoisedSampleCost&) = delete;

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  void copy_out(double* residuals, double** jacobians) const;

  ceres::CostFunction* inner_;
  int free_count_;
  std::array<double, kNumChannels> sigma_;
  const ResidualWhitening* whitening_;
  JacobianMemo* memo_;
};

/// One sample's cost for a window solve: memoised when `memo` is non-null,
/// whitened when `whitening` is non-null and active (both must outlive it).
ceres::CostFunction* make_window_cost(const FitModel& m, const FitSample& sample, JacobianMemo* memo,
                                      const ResidualWhitening* whitening = nullptr);

}  // namespace wtim::estimator
