#include "wtim/estimator/window_solver.h"

#include <algorithm>
#include <array>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include "wtim/estimator/free_parameters.h"
#include "wtim/estimator/row_group_cost.h"
#include "solver_setup.h"
#include "wtim/equilibrium.h"

namespace wtim::estimator {

namespace detail {

namespace {
/// A with A^T A = the prior's information, so that NormalPrior's cost
/// |A (x - mean)|^2 is the prior's: 1/sigma on the diagonal of a diagonal prior.
Eigen::MatrixXd prior_sqrt_information(const Prior& prior, int n) {
  if (prior.covariance_si.rows() != n) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) a(i, i) = 1.0 / prior.std_si[static_cast<std::size_t>(i)];
    return a;
  }
  return Eigen::LLT<Eigen::MatrixXd>(prior_information(prior, n)).matrixU();
}

Eigen::VectorXd prior_mean(const Prior& prior, int n) {
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) b[i] = prior.mean_si[static_cast<std::size_t>(i)];
  return b;
}

// Not summary.num_successful_steps: Ceres counts the start point (entry 0 of
// the iterations) as successful, so a solve whose one step was rejected says 1.
int accepted_steps(const ceres::Solver::Summary& summary) {
  if (summary.iterations.empty()) return 0;  // stopped before the start point was evaluated
  return static_cast<int>(std::count_if(summary.iterations.begin() + 1, summary.iterations.end(),
                                        [](const ceres::IterationSummary& it) { return it.step_is_successful; }));
}
}  // namespace

ceres::Solver::Options solver_options(const SolverBudget& budget) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_SCHUR;  // the sinkages are a diagonal block: eliminate them
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.max_num_iterations = budget.max_iterations;
  o.initial_trust_region_radius = budget.initial_trust_region_radius;
  o.max_solver_time_in_seconds = budget.max_solver_time_s;
  o.num_threads = 1;  // deterministic, and the estimator runs beside a control loop
  o.function_tolerance = budget.function_tolerance;
  o.gradient_tolerance = 1e-12;
  o.parameter_tolerance = 1e-10;
  // With bounds, Ceres follows each trust-region step by a projected line
  // search that evaluates full Jacobians: 2-3x the cost of an iteration.
  // Candidates are still clamped to the bounds without it.
  o.max_num_line_search_step_size_iterations = 0;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

void add_prior_and_bounds(const FitModel& m, const Prior& prior, ceres::Problem* problem, double* theta) {
  const int k = m.free.size();
  problem->AddResidualBlock(new ceres::NormalPrior(prior_sqrt_information(prior, k), prior_mean(prior, k)), nullptr,
                            theta);
  for (int i = 0; i < k; ++i) {
    const Bounds b = physical_bounds(m.free.id(i));
    theta[i] = std::clamp(theta[i], b.lower, b.upper);
    problem->SetParameterLowerBound(theta, i, b.lower);
    problem->SetParameterUpperBound(theta, i, b.upper);
  }
}

SolveOutcome outcome_of(const ceres::Solver::Summary& summary) {
  SolveOutcome out;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;  // entry 0 is the start point
  out.successful_steps = accepted_steps(summary);
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.usable = summary.IsSolutionUsable();
  out.termination = ceres::TerminationTypeToString(summary.termination_type);
  out.message = summary.message;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.solver_time_s = summary.total_time_in_seconds;
  out.jacobian_evaluations = summary.num_jacobian_evaluations;
  out.residual_evaluations = summary.num_residual_evaluations;
  return out;
}

}  // namespace detail

namespace {
constexpr double kGuessSinkageFraction = 0.2;

/// An IterationObserver as a Ceres callback.
class IterationReporter : public ceres::IterationCallback {
 public:
  explicit IterationReporter(const IterationObserver& f) : f_(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    f_(s.iteration, s.cost);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const IterationObserver& f_;
};

/// A^T Q A of one sample (MarginalQuadratic::output_information) from its
/// channel rows.  Row 0, the load equilibrium, carries the load's error: an
/// input's.
/// k x k, on the stack: it is built for every sample of every window.
using OutputPart = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxFreeParams, kMaxFreeParams>;
template <typename Jacobian>
OutputPart output_part(const FitSample& s, const ResidualWhitening* w, const Jacobian& a) {
  const auto channels = a.bottomRows(kNumChannels);
  if (w == nullptr || !w->active) return channels.transpose() * channels;
  Eigen::Matrix<double, kNumChannels, 1> variance;
  for (int c = 0; c < kNumChannels; ++c) {
    const double sigma = w->sigma[static_cast<std::size_t>(c)];
    variance(c) = s.has(c) ? sigma * sigma : 1.0;  // absent channels: an identity block (input_noise.cpp)
  }
  const Eigen::Matrix<double, kNumChannels, kNumChannels> q =
      w->inv_chol * variance.asDiagonal() * w->inv_chol.transpose();
  return channels.transpose() * q * channels;
}
}  // namespace

namespace detail {

void add_row_groups(const FitModel& m, const FitSample* samples, int n, double* sinkage_m, JacobianMemo* const* memo,
                    const ResidualWhitening* whitening, const AddRowGroup& add, ceres::Problem* problem,
                    ceres::ParameterBlockOrdering* ordering) {
  const double r = m.params.radius_m();
  constexpr int kGroup = RowGroupCost::kRowsPerBlock;
  for (int first = 0; first < n; first += kGroup) {
    const int count = std::min(kGroup, n - first);
    std::array<std::unique_ptr<ceres::CostFunction>, kGroup> rows;
    for (int j = 0; j < count; ++j) {
      const int i = first + j;
      rows[static_cast<std::size_t>(j)].reset(make_window_cost(m, samples[i], memo != nullptr ? memo[i] : nullptr,
                                                               whitening != nullptr ? &whitening[i] : nullptr));
      sinkage_m[i] = std::clamp(sinkage_m[i], kMinSinkageFraction * r, kMaxLatentSinkageFraction * r);
    }
    double* sinkages = &sinkage_m[first];  // the group's, contiguous
    add(std::make_unique<RowGroupCost>(std::move(rows), count, m.free.size()), sinkages);
    for (int j = 0; j < count; ++j) {
      problem->SetParameterLowerBound(sinkages, j, kMinSinkageFraction * r);
      problem->SetParameterUpperBound(sinkages, j, kMaxLatentSinkageFraction * r);
    }
    ordering->AddElementToGroup(sinkages, 0);
  }
}

std::unique_ptr<ceres::IterationCallback> report_iterations(const IterationObserver* on_iteration,
                                                            ceres::Solver::Options* options) {
  if (on_iteration == nullptr || !*on_iteration) return nullptr;
  auto reporter = std::make_unique<IterationReporter>(*on_iteration);
  options->callbacks.push_back(reporter.get());
  return reporter;
}

}  // namespace detail

int initialise_sinkages(const FitModel& m, const double* theta, const FitSample* samples, int n, double* sinkage_m) {
  const Params<double> p = m.with(theta);
  const double r = p.radius_m();
  int failed = 0;
  for (int i = 0; i < n; ++i) {
    if (sinkage_m[i] > 0.0) continue;
    EquilibriumResult eq;
    const Status st =
        solve_equilibrium(p, m.options, samples[i].load_N, samples[i].slip, samples[i].slip_angle_rad, {}, &eq);
    const bool inside = st.ok() && eq.output.sinkage_m < kMaxLatentSinkageFraction * r;
    sinkage_m[i] = inside ? std::max(eq.output.sinkage_m, 2.0 * kMinSinkageFraction * r) : kGuessSinkageFraction * r;
    failed += inside ? 0 : 1;
  }
  return failed;
}

SolveOutcome solve_window(const FitModel& m, const Prior& prior, const SolverBudget& budget, const FitSample* samples,
                          int n, double* theta, double* sinkage_m, JacobianMemo* const* memo,
                          const IterationObserver* on_iteration, const ResidualWhitening* whitening) {
  ceres::Problem problem;
  auto* ordering = new ceres::ParameterBlockOrdering;
  const auto add = [&problem, theta](std::unique_ptr<ceres::CostFunction> cost, double* sinkages) {
    problem.AddResidualBlock(cost.release(), nullptr, theta, sinkages);
  };
  detail::add_row_groups(m, samples, n, sinkage_m, memo, whitening, add, &problem, ordering);
  detail::add_prior_and_bounds(m, prior, &problem, theta);
  ordering->AddElementToGroup(theta, 1);

  ceres::Solver::Options options = detail::solver_options(budget);
  options.linear_solver_ordering.reset(ordering);
  const std::unique_ptr<ceres::IterationCallback> reporter = detail::report_iterations(on_iteration, &options);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return detail::outcome_of(summary);
}

MarginalQuadratic marginal_quadratic(const FitModel& m, const FitSample* samples, int n, const double* theta,
                                     const double* sinkage_m, JacobianMemo* const* memo,
                                     const ResidualWhitening* whitening, bool with_scores, bool with_slip_scores) {
  const int k = m.free.size();
  MarginalQuadratic q{Eigen::MatrixXd::Zero(k, k), Eigen::VectorXd::Zero(k), 0, {}, {}, {}, {}, {}};
  if (with_scores) {
    q.scores.setZero(n, k);
    q.output_information.setZero(k, k);
    q.information_diagonals.setZero(n, k);
    q.output_diagonals.setZero(n, k);
  }
  with_slip_scores = with_slip_scores && whitening != nullptr;
  if (with_slip_scores) q.slip_scores.setZero(n, k);
  Eigen::VectorXd slip_shift = Eigen::VectorXd::Zero(kSampleResiduals);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> j_theta(kSampleResiduals, k);
  Eigen::VectorXd j_h(kSampleResiduals);
  Eigen::VectorXd residual(kSampleResiduals);
  for (int i = 0; i < n; ++i) {
    std::unique_ptr<ceres::CostFunction> cost(make_window_cost(m, samples[i], memo != nullptr ? memo[i] : nullptr,
                                                               whitening != nullptr ? &whitening[i] : nullptr));
    const double* blocks[2] = {theta, &sinkage_m[i]};
    double* jacobians[2] = {j_theta.data(), j_h.data()};
    if (!cost->Evaluate(blocks, residual.data(), jacobians)) {
      ++q.failed;
      continue;
    }
    // Eliminate the sample's own sinkage by projecting Jt onto the complement
    // of jh: A = (I - jh jh^T / jh^T jh) Jt, then I += A^T A, g += A^T r.
    // Equal to Jt^T Jt - (Jt^T jh)(jh^T Jt) / jh^T jh, but positive
    // semi-definite as computed: that difference of two terms of 1e24 (the
    // stiff F_z = W row) cancelled to an indefinite matrix, and a fit
    // reported NaN sigmas as a success (the whole_fit fuzzer's find).
    const double hh = j_h.squaredNorm();
    if (hh > 0.0) j_theta -= j_h * (j_h.transpose() * j_theta) / hh;
    q.information += j_theta.transpose() * j_theta;
    q.gradient += j_theta.transpose() * residual;
    if (with_scores) {
      q.scores.row(i) = (j_theta.transpose() * residual).transpose();
      const OutputPart output = output_part(samples[i], whitening != nullptr ? &whitening[i] : nullptr, j_theta);
      q.output_information += output;
      q.information_diagonals.row(i) = j_theta.colwise().squaredNorm();
      q.output_diagonals.row(i) = output.diagonal().transpose();
    }
    if (with_slip_scores && whitening[i].active) {
      slip_shift.tail<kNumChannels>() = whitening[i].slip_response;  // row 0, the equilibrium, does not move
      q.slip_scores.row(i) = (j_theta.transpose() * slip_shift).transpose();
    }
  }
  return q;
}

bool sample_score(const FitModel& m, const FitSample& sample, const double* theta, const ResidualWhitening* whitening,
                  double initial_sinkage_m, double* score, double* information, double* output_information) {
  EquilibriumSettings cfg;
  cfg.initial_sinkage_m = initial_sinkage_m > 0.0 ? initial_sinkage_m : 0.0;
  EquilibriumResult eq;
  const Status st = solve_equilibrium(m.with(theta), m.options, sample.load_N, sample.slip, sample.slip_angle_rad, cfg, &eq);
  if (!st.ok()) return false;
  double sinkage_m = eq.output.sinkage_m;
  const MarginalQuadratic q = marginal_quadratic(m, &sample, 1, theta, &sinkage_m, nullptr, whitening, true);
  if (q.failed > 0 || !q.scores.allFinite() || !q.information.allFinite()) return false;
  const int k = m.free.size();
  std::copy(q.scores.data(), q.scores.data() + k, score);
  std::copy(q.information.data(), q.information.data() + k * k, information);
  if (output_information != nullptr)
    std::copy(q.output_information.data(), q.output_information.data() + k * k, output_information);
  return true;
}

Eigen::MatrixXd marginal_information(const FitModel& m, const FitSample* samples, int n, const double* theta,
                                     const double* sinkage_m, int* failed, JacobianMemo* const* memo,
                                     const ResidualWhitening* whitening) {
  MarginalQuadratic q = marginal_quadratic(m, samples, n, theta, sinkage_m, memo, whitening);
  *failed = q.failed;
  return std::move(q.information);
}

int whiten_window(const FitModel& m, const double* theta, const FitSample* samples, int n, const double* sinkage_m,
                  ResidualWhitening* whitening) {
  const Params<double> p = m.with(theta);
  int active = 0;
  for (int i = 0; i < n; ++i) {
    ResidualWhitening& w = whitening[i];
    active += whiten_sample(p, m.options, samples[i], sinkage_m[i], &w) ? 1 : 0;
    std::copy(theta, theta + m.free.size(), w.theta.begin());
  }
  return active;
}

}  // namespace wtim::estimator
