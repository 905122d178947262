#include "wtim/estimator/errors_in_variables.h"

#include <algorithm>
#include <memory>

#include <Eigen/QR>
#include <ceres/ceres.h>
#include <ceres/dynamic_autodiff_cost_function.h>
#include <ceres/manifold.h>

#include "solver_setup.h"
#include "wtim/estimator/sample_cost.h"
#include "wtim/evaluator.h"

namespace wtim::estimator {

namespace {

constexpr int kLatent = 4;  // h, s, beta, W

// One instantiation of the model in Jets for every number of free
// parameters: this is the reference, not a hot path, and six fixed-size
// AutoDiffCostFunction instantiations made this the slowest file of the
// build (89 s under ASan).  Ceres' DynamicAutoDiffCostFunction evaluates the
// derivatives kEivStride at a time: c, phi, K and the four latents in one pass.
constexpr int kEivStride = 3 + kLatent;

class EivSampleCost {
 public:
  EivSampleCost(const FitModel& m, const FitSample& s) : m_(m), s_(s) {}

  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    const T* theta = blocks[0];
    const T* z = blocks[1];
    Params<T> p = m_.params.cast<T>();
    for (int i = 0; i < m_.free.size(); ++i) p[m_.free.id(i)] = theta[i];
    WheelOutput<T> out;
    if (!evaluate_at_sinkage(p, m_.options, z[0], z[1], z[2], &out).ok()) return false;
    residual[0] = (out.wrench.force_N.z() - z[3]) / T(m_.residual.equilibrium_rel_sigma * s_.load_N);
    const std::array<T, kNumChannels> pred = predicted_channels(p, m_.options, out, s_);
    for (int c = 0; c < kNumChannels; ++c) {
      const auto i = static_cast<std::size_t>(c);
      residual[c + 1] = s_.has(c) ? huber_residual(T((pred[i] - T(s_.value[i])) / T(s_.sigma[i])),
                                                   m_.residual.huber_threshold)
                                  : T(0.0);
    }
    const std::array<double, kNumInputs> measured = {s_.slip, s_.slip_angle_rad, s_.load_N};
    for (int u = 0; u < kNumInputs; ++u) {
      const double sigma = s_.input_sigma[static_cast<std::size_t>(u)];
      residual[kSampleResiduals + u] =
          sigma > 0.0 ? T((z[u + 1] - T(measured[static_cast<std::size_t>(u)])) / T(sigma)) : T(0.0);
    }
    return true;
  }

 private:
  const FitModel& m_;
  const FitSample& s_;
};

ceres::CostFunction* make_eiv_cost(const FitModel& m, const FitSample& s) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<EivSampleCost, kEivStride>(new EivSampleCost(m, s));
  cost->AddParameterBlock(m.free.size());
  cost->AddParameterBlock(kLatent);
  cost->SetNumResiduals(kEivResiduals);
  return cost;
}

/// The latent components held at their measured value: the exact inputs.
std::vector<int> exact_components(const FitSample& s) {
  std::vector<int> fixed;
  for (int u = 0; u < kNumInputs; ++u) {
    if (!(s.input_sigma[static_cast<std::size_t>(u)] > 0.0)) fixed.push_back(u + 1);
  }
  return fixed;
}

}  // namespace

std::vector<LatentInputs> initial_latents(const FitSample* samples, int n, const double* sinkage_m) {
  std::vector<LatentInputs> z(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    z[static_cast<std::size_t>(i)] = {sinkage_m[i], samples[i].slip, samples[i].slip_angle_rad, samples[i].load_N};
  }
  return z;
}

SolveOutcome solve_errors_in_variables(const FitModel& m, const Prior& prior, const SolverBudget& budget,
                                       const FitSample* samples, int n, double* theta, std::vector<LatentInputs>* z) {
  const double r = m.params.radius_m();
  ceres::Problem problem;
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (int i = 0; i < n; ++i) {
    double* zi = (*z)[static_cast<std::size_t>(i)].data();
    problem.AddResidualBlock(make_eiv_cost(m, samples[i]), nullptr, theta, zi);
    zi[0] = std::clamp(zi[0], kMinSinkageFraction * r, kMaxLatentSinkageFraction * r);
    problem.SetParameterLowerBound(zi, 0, kMinSinkageFraction * r);
    problem.SetParameterUpperBound(zi, 0, kMaxLatentSinkageFraction * r);
    problem.SetParameterLowerBound(zi, 1, -1.0);
    problem.SetParameterUpperBound(zi, 1, 1.0);
    problem.SetParameterLowerBound(zi, 3, 1e-6 * samples[i].load_N);
    const std::vector<int> fixed = exact_components(samples[i]);
    if (!fixed.empty()) problem.SetManifold(zi, new ceres::SubsetManifold(kLatent, fixed));
    ordering->AddElementToGroup(zi, 0);
  }
  detail::add_prior_and_bounds(m, prior, &problem, theta);
  ordering->AddElementToGroup(theta, 1);
  ceres::Solver::Options options = detail::solver_options(budget);  // the latent blocks are eliminated
  options.linear_solver_ordering.reset(ordering);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return detail::outcome_of(summary);
}

MarginalQuadratic eiv_marginal_quadratic(const FitModel& m, const FitSample* samples, int n, const double* theta,
                                         const std::vector<LatentInputs>& z) {
  const int k = m.free.size();
  MarginalQuadratic q{Eigen::MatrixXd::Zero(k, k), Eigen::VectorXd::Zero(k), 0, {}, {}, {}, {}, {}};
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j_theta(kEivResiduals, k);
  Eigen::Matrix<double, kEivResiduals, kLatent, Eigen::RowMajor> j_z;
  Eigen::VectorXd residual(kEivResiduals);
  for (int i = 0; i < n; ++i) {
    std::unique_ptr<ceres::CostFunction> cost(make_eiv_cost(m, samples[i]));
    const double* blocks[2] = {theta, z[static_cast<std::size_t>(i)].data()};
    double* jacobians[2] = {j_theta.data(), j_z.data()};
    if (!cost->Evaluate(blocks, residual.data(), jacobians)) {
      ++q.failed;
      continue;
    }
    for (int c : exact_components(samples[i])) j_z.col(c).setZero();  // held: not a direction
    // Project Jt on the complement of the latent block's column space (as
    // window_solver.cpp does for the sinkage alone): PSD as computed.
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(j_z);
    const Eigen::MatrixXd basis = Eigen::MatrixXd(qr.householderQ()).leftCols(qr.rank());
    const Eigen::MatrixXd a = j_theta - basis * (basis.transpose() * j_theta);
    q.information += a.transpose() * a;
    q.gradient += a.transpose() * residual;
  }
  return q;
}

EivChi2 eiv_chi2(const FitModel& m, const FitSample* samples, int n, const double* theta,
                 const std::vector<LatentInputs>& z) {
  EivChi2 out;
  std::array<double, kEivResiduals> residual{};
  for (int i = 0; i < n; ++i) {
    std::unique_ptr<ceres::CostFunction> cost(make_eiv_cost(m, samples[i]));
    const double* blocks[2] = {theta, z[static_cast<std::size_t>(i)].data()};
    if (!cost->Evaluate(blocks, residual.data(), nullptr)) {
      ++out.failed;
      continue;
    }
    const FitSample& s = samples[i];
    for (int c = 0; c < kNumChannels; ++c) {
      if (!s.has(c)) continue;
      const double r = huber_inverse(residual[static_cast<std::size_t>(c + 1)], m.residual.huber_threshold);
      out.chi2 += r * r;
      ++out.channel_values;
    }
    for (int u = 0; u < kNumInputs; ++u) {
      if (!(s.input_sigma[static_cast<std::size_t>(u)] > 0.0)) continue;
      const double r = residual[static_cast<std::size_t>(kSampleResiduals + u)];
      out.chi2 += r * r;
    }
  }
  return out;
}

}  // namespace wtim::estimator
