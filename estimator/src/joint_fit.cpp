#include "wtim/estimator/joint_fit.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include "fit_preparation.h"
#include "solver_setup.h"
#include "wtim/estimator/classifier.h"
#include "wtim/estimator/input_noise.h"
#include "wtim/estimator/joint_theta_cost.h"
#include "wtim/estimator/residual_stats.h"

namespace wtim::estimator {

namespace {
using detail::say;
using Slot = JointThetaCost::Slot;

/// A dataset in the joint problem: its model and samples, and where its
/// free parameters live in the joint vector.
struct Part {
  FitModel model;
  detail::PreparedSamples prep;
  std::vector<ResidualWhitening> whitening;  ///< empty: no sample states input noise
  std::vector<Slot> slots;                   ///< by the dataset's free index
  int own_offset = 0;                        ///< of its own block in the joint vector
  int own_size = 0;

  const ResidualWhitening* white() const { return whitening.empty() ? nullptr : whitening.data(); }
  int joint_index(int i) const {
    const Slot& s = slots[static_cast<std::size_t>(i)];
    return s.shared ? s.index : own_offset + s.index;
  }
  std::array<double, kMaxFreeParams> theta(const std::vector<double>& x) const {
    std::array<double, kMaxFreeParams> t{};
    for (int i = 0; i < model.free.size(); ++i) t[static_cast<std::size_t>(i)] = x[static_cast<std::size_t>(joint_index(i))];
    return t;
  }
  /// Whether this dataset's prior gives entry i's prior: its own
  /// parameters always, the shared ones for the first dataset only.
  bool owns(int i, bool first_dataset) const { return !slots[static_cast<std::size_t>(i)].shared || first_dataset; }
};

std::string dataset_name(std::size_t d) { return "dataset " + std::to_string(d + 1); }

void check_input(const JointFitInput& in) {
  if (in.datasets.size() < 2) {
    throw FitError("a joint fit needs at least two datasets, got " + std::to_string(in.datasets.size()));
  }
  const FreeParameters& free = in.datasets[0].free;
  for (std::size_t d = 1; d < in.datasets.size(); ++d) {
    if (in.datasets[d].free.ids() != free.ids()) throw FitError(dataset_name(d) + " frees other parameters than dataset 1");
  }
  if (in.shared.size() == 0) throw FitError("a joint fit needs at least one shared parameter");
  for (Param id : in.shared.ids()) {
    if (free.index_of(id) < 0) throw FitError(std::string("the shared parameter '") + param_info(id).path + "' is not free");
  }
}

std::vector<Slot> slots_of(const FreeParameters& free, const FreeParameters& shared) {
  std::vector<Slot> slots;
  int own = 0;
  for (int i = 0; i < free.size(); ++i) {
    const int s = shared.index_of(free.id(i));
    slots.push_back(s >= 0 ? Slot{true, s} : Slot{false, own++});
  }
  return slots;
}

/// Each dataset alone, by the single fit; a dataset that cannot be fitted
/// at all is named.
std::vector<FitResult> fit_alone(const JointFitInput& in, const BatchFitSettings& settings) {
  std::vector<FitResult> alone;
  for (std::size_t d = 0; d < in.datasets.size(); ++d) {
    say(settings, dataset_name(d) + " alone");
    try {
      alone.push_back(fit_batch(in.datasets[d], settings));
    } catch (const FitError& e) {
      throw FitError(dataset_name(d) + ": " + e.what());
    }
  }
  return alone;
}

struct JointPrior {
  Eigen::VectorXd mean_si;
  Eigen::MatrixXd covariance_si;  ///< block diagonal: shared, then each dataset's own
};

/// The shared block from the first dataset's prior, each own block from
/// its dataset's; correlations between a shared and an own parameter in a
/// dataset's prior are dropped.
JointPrior joint_prior(const JointFitInput& in, const std::vector<Part>& parts, int size) {
  JointPrior p{Eigen::VectorXd::Zero(size), Eigen::MatrixXd::Zero(size, size)};
  for (std::size_t d = 0; d < parts.size(); ++d) {
    const Part& part = parts[d];
    const int k = part.model.free.size();
    const Eigen::MatrixXd c = prior_covariance(in.datasets[d].prior, k);
    for (int a = 0; a < k; ++a) {
      if (!part.owns(a, d == 0)) continue;
      p.mean_si[part.joint_index(a)] = in.datasets[d].prior.mean_si[static_cast<std::size_t>(a)];
      for (int b = 0; b < k; ++b) {
        if (part.owns(b, d == 0) && part.slots[static_cast<std::size_t>(a)].shared == part.slots[static_cast<std::size_t>(b)].shared) {
          p.covariance_si(part.joint_index(a), part.joint_index(b)) = c(a, b);
        }
      }
    }
  }
  return p;
}

/// The start: each own parameter at its alone fit, the shared ones at the
/// information-weighted mean of the alone fits (the joint solution of their
/// linearisations); a failed alone fit gives its config's values.
std::vector<double> joint_start(const JointFitInput& in, const std::vector<Part>& parts,
                                const std::vector<FitResult>& alone, int size) {
  std::vector<double> x(static_cast<std::size_t>(size), 0.0);
  const int ks = in.shared.size();
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(ks, ks);
  Eigen::VectorXd wx = Eigen::VectorXd::Zero(ks);
  for (std::size_t d = 0; d < parts.size(); ++d) {
    const Part& part = parts[d];
    const Params<double>& at = alone[d].failed ? in.datasets[d].model.params : alone[d].params;
    for (int i = 0; i < part.model.free.size(); ++i) x[static_cast<std::size_t>(part.joint_index(i))] = at[part.model.free.id(i)];
    if (alone[d].failed) continue;
    Eigen::MatrixXd c(ks, ks);
    Eigen::VectorXd v(ks);
    for (int a = 0; a < ks; ++a) {
      const int ia = part.model.free.index_of(in.shared.id(a));
      v[a] = alone[d].params[in.shared.id(a)];
      for (int b = 0; b < ks; ++b) c(a, b) = alone[d].posterior.covariance_si(ia, part.model.free.index_of(in.shared.id(b)));
    }
    const Eigen::MatrixXd info = c.ldlt().solve(Eigen::MatrixXd::Identity(ks, ks));
    w += info;
    wx += info * v;
  }
  if (w.norm() > 0.0) {
    const Eigen::VectorXd mean = w.ldlt().solve(wx);
    for (int a = 0; a < ks; ++a) x[static_cast<std::size_t>(a)] = mean[a];
  } else {
    for (int a = 0; a < ks; ++a) x[static_cast<std::size_t>(a)] = in.datasets[0].model.params[in.shared.id(a)];
  }
  // Inside the bounds: of two disagreeing, correlated estimates the weighted
  // mean can leave them (c = -89 Pa from wheels whose phi differed by 3 deg),
  // and no sample can be evaluated there.
  for (const Part& p : parts) {
    for (int i = 0; i < p.model.free.size(); ++i) {
      const Bounds b = physical_bounds(p.model.free.id(i));
      double& v = x[static_cast<std::size_t>(p.joint_index(i))];
      v = std::clamp(v, b.lower, b.upper);
    }
  }
  return x;
}

/// The part of each dataset, its samples prepared at the start as a single
/// fit prepares them; a robust-estimated sigma starts at its alone fit's.
std::vector<Part> make_parts(JointFitInput* in, const BatchFitSettings& settings, int* size) {
  std::vector<Part> parts(in->datasets.size());
  int offset = in->shared.size();
  for (std::size_t d = 0; d < parts.size(); ++d) {
    FitInput& data = in->datasets[d];
    Part& p = parts[d];
    p.model = FitModel{data.model.params, data.model.options, data.free, settings.residual};
    p.slots = slots_of(data.free, in->shared);
    p.own_offset = offset;
    p.own_size = data.free.size() - in->shared.size();
    offset += p.own_size;
  }
  *size = offset;
  return parts;
}

void prepare_parts(JointFitInput* in, const std::vector<FitResult>& alone, const std::vector<double>& x,
                   const BatchFitSettings& settings, std::vector<Part>* parts) {
  for (std::size_t d = 0; d < parts->size(); ++d) {
    Part& p = (*parts)[d];
    const std::array<double, kMaxFreeParams> theta = p.theta(x);
    try {
      p.prep = detail::prepare_samples(std::move(in->datasets[d].samples), in->datasets[d].noise, p.model, theta.data(),
                                       settings);
    } catch (const FitError& e) {
      throw FitError(dataset_name(d) + ": " + e.what());
    }
    for (int c = 0; c < kNumChannels; ++c) {
      const auto i = static_cast<std::size_t>(c);
      if (p.prep.source[i] == NoiseSource::kRobustEstimate && !alone[d].failed && alone[d].channels[i].sigma > 0.0) {
        assign_sigma(c, alone[d].channels[i].sigma, &p.prep.samples);
      }
    }
    const bool any_input_noise = std::any_of(p.prep.samples.begin(), p.prep.samples.end(),
                                             [](const FitSample& s) { return s.has_input_noise(); });
    if (any_input_noise) p.whitening.resize(p.prep.samples.size());
  }
}

void rewhiten(const std::vector<double>& x, std::vector<Part>* parts) {
  for (Part& p : *parts) {
    if (p.whitening.empty()) continue;
    const std::array<double, kMaxFreeParams> theta = p.theta(x);
    whiten_window(p.model, theta.data(), p.prep.samples.data(), p.prep.size(), p.prep.sinkage_m.data(),
                  p.whitening.data());
  }
}

/// A with A^T A = the inverse of a covariance block, for NormalPrior.
Eigen::MatrixXd sqrt_information(const Eigen::MatrixXd& covariance) {
  const auto k = covariance.rows();
  return Eigen::LLT<Eigen::MatrixXd>(covariance.ldlt().solve(Eigen::MatrixXd::Identity(k, k))).matrixU();
}

void add_block_prior(const JointPrior& prior, int offset, int size, ceres::Problem* problem, double* block) {
  problem->AddResidualBlock(new ceres::NormalPrior(sqrt_information(prior.covariance_si.block(offset, offset, size, size)),
                                                   prior.mean_si.segment(offset, size)),
                            nullptr, block);
}

/// Every dataset's rows in one problem, the sinkages eliminated first.
SolveOutcome solve_joint(std::vector<Part>* parts, const JointPrior& prior, const JointFitInput& in,
                         const SolverBudget& budget, const IterationObserver* on_iteration, std::vector<double>* x) {
  ceres::Problem problem;
  auto* ordering = new ceres::ParameterBlockOrdering;
  const int ks = in.shared.size();
  for (Part& p : *parts) {
    double* own = p.own_size > 0 ? x->data() + p.own_offset : nullptr;
    const auto add = [&problem, &p, x, own, ks](std::unique_ptr<ceres::CostFunction> cost, double* sinkages) {
      std::vector<double*> blocks{x->data()};
      if (own != nullptr) blocks.push_back(own);
      blocks.push_back(sinkages);
      problem.AddResidualBlock(new JointThetaCost(std::move(cost), p.slots, ks, p.own_size), nullptr, blocks);
    };
    detail::add_row_groups(p.model, p.prep.samples.data(), p.prep.size(), p.prep.sinkage_m.data(), nullptr, p.white(),
                           add, &problem, ordering);
  }
  add_block_prior(prior, 0, ks, &problem, x->data());
  ordering->AddElementToGroup(x->data(), 1);
  for (const Part& p : *parts) {
    if (p.own_size == 0) continue;
    add_block_prior(prior, p.own_offset, p.own_size, &problem, x->data() + p.own_offset);
    ordering->AddElementToGroup(x->data() + p.own_offset, 1);
  }
  // Bounds, by entry: a shared entry's are those of its parameter.
  for (const Part& p : *parts) {
    for (int i = 0; i < p.model.free.size(); ++i) {
      const int j = p.joint_index(i);
      const Slot& s = p.slots[static_cast<std::size_t>(i)];
      double* block = s.shared ? x->data() : x->data() + p.own_offset;
      const Bounds b = physical_bounds(p.model.free.id(i));
      (*x)[static_cast<std::size_t>(j)] = std::clamp((*x)[static_cast<std::size_t>(j)], b.lower, b.upper);
      problem.SetParameterLowerBound(block, s.index, b.lower);
      problem.SetParameterUpperBound(block, s.index, b.upper);
    }
  }
  ceres::Solver::Options options = detail::solver_options(budget);
  options.linear_solver_ordering.reset(ordering);
  const std::unique_ptr<ceres::IterationCallback> reporter = detail::report_iterations(on_iteration, &options);
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return detail::outcome_of(summary);
}

/// The data's information and gradient over the joint vector: each
/// dataset's marginal (sinkages eliminated), embedded.
MarginalQuadratic joint_quadratic(const std::vector<Part>& parts, const std::vector<double>& x, int size) {
  MarginalQuadratic q{Eigen::MatrixXd::Zero(size, size), Eigen::VectorXd::Zero(size), 0, {}, {}, {}, {}, {}};
  for (const Part& p : parts) {
    const std::array<double, kMaxFreeParams> theta = p.theta(x);
    const MarginalQuadratic d = marginal_quadratic(p.model, p.prep.samples.data(), p.prep.size(), theta.data(),
                                                   p.prep.sinkage_m.data(), nullptr, p.white());
    q.failed += d.failed;
    for (int a = 0; a < p.model.free.size(); ++a) {
      q.gradient[p.joint_index(a)] += d.gradient[a];
      for (int b = 0; b < p.model.free.size(); ++b) q.information(p.joint_index(a), p.joint_index(b)) += d.information(a, b);
    }
  }
  return q;
}

/// The posterior over the joint vector, identifiable by the accuracy targets.
Posterior joint_posterior(const Eigen::MatrixXd& information, const JointPrior& prior, const std::vector<Part>& parts,
                          const std::vector<double>& x, const AccuracyTargets& targets) {
  const Eigen::MatrixXd l = Eigen::LLT<Eigen::MatrixXd>(prior.covariance_si).matrixL();
  Posterior post = analyse_posterior(information, l, prior.covariance_si.diagonal().cwiseSqrt(), targets.prior_ratio);
  for (const Part& p : parts) {
    for (int i = 0; i < p.model.free.size(); ++i) {
      const auto j = static_cast<std::size_t>(p.joint_index(i));
      post.identifiable[j] = post.well_posed && identifiable(targets, p.model.free.id(i), x[j],
                                                             post.std_si[static_cast<Eigen::Index>(j)],
                                                             post.std_ratio[static_cast<Eigen::Index>(j)]);
    }
  }
  return post;
}

/// 1/2 (x - mean)^T P^-1 (x - mean): a prior's part of a solve's cost.
double prior_cost(const Eigen::VectorXd& offset, const Eigen::MatrixXd& covariance) {
  return 0.5 * offset.dot(covariance.ldlt().solve(offset));
}

/// A dataset's fit alone again, from its alone solution, on the joint fit's
/// footing: the same samples, sigmas (a robust sigma is re-estimated in each
/// fit), whitening and start sinkages.  Its data cost (the solve's minus its
/// prior's) is what the dataset's own parameters achieve.
/// False when that solve is not usable: its cost then says nothing.
bool alone_data_cost(const Part& p, const FitInput& in, const FitResult& alone, const SolverBudget& budget,
                     double* cost) {
  const int k = p.model.free.size();
  std::array<double, kMaxFreeParams> theta{};
  for (int i = 0; i < k; ++i) theta[static_cast<std::size_t>(i)] = alone.params[p.model.free.id(i)];
  std::vector<double> sinkage = p.prep.sinkage_m;
  const SolveOutcome o = solve_window(p.model, in.prior, budget, p.prep.samples.data(), p.prep.size(), theta.data(),
                                      sinkage.data(), nullptr, nullptr, p.white());
  if (!o.usable || !detail::solve_failure(o).empty()) return false;
  Eigen::VectorXd offset(k);
  for (int i = 0; i < k; ++i) offset[i] = theta[static_cast<std::size_t>(i)] - in.prior.mean_si[static_cast<std::size_t>(i)];
  *cost = o.final_cost - prior_cost(offset, prior_covariance(in.prior, k));
  return true;
}

/// The likelihood-ratio test from the solves' own objectives (the robust
/// cost they minimise, equilibrium rows included, priors taken out):
/// neither plain chi2 (not what a Huber fit minimises: under a misfit the
/// joint solution had a smaller plain chi2 than a dataset's own fit) nor
/// residuals at re-solved equilibrium sinkages (an exact channel's sigma of
/// 1e-16 turned the equilibrium solver's tolerance into a chi2 of 1e10).
JointAgreement agreement_test(const std::vector<Part>& parts, const JointFitInput& in,
                              const std::vector<FitResult>& alone, const JointPrior& prior, const std::vector<double>& x,
                              const SolveOutcome& joint, const SolverBudget& budget) {
  JointAgreement a;
  for (std::size_t d = 0; d < parts.size(); ++d) {
    if (alone[d].failed) {
      a.untested_reason = dataset_name(d) + "'s fit alone failed: " + alone[d].failure;
      return a;
    }
  }
  const Eigen::VectorXd offset = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())) - prior.mean_si;
  a.joint_chi2 = 2.0 * (joint.final_cost - prior_cost(offset, prior.covariance_si));
  int dof_alone = 0;
  for (std::size_t d = 0; d < parts.size(); ++d) {
    double cost = 0.0;
    if (!alone_data_cost(parts[d], in.datasets[d], alone[d], budget, &cost)) {
      a.untested_reason = dataset_name(d) + "'s fit alone, re-solved with the joint fit's sigmas, failed";
      a.joint_chi2 = 0.0;
      a.alone_chi2 = 0.0;
      return a;
    }
    a.alone_chi2 += 2.0 * cost;
    dof_alone += alone[d].dof;
  }
  a.tested = true;
  a.dof = in.shared.size() * static_cast<int>(parts.size() - 1);
  // The joint solution is the alone ones constrained, so delta >= 0 up to
  // the solvers' tolerance.
  a.delta_chi2 = std::max(0.0, a.joint_chi2 - a.alone_chi2);
  if (chi2_above_noise(a.alone_chi2, dof_alone)) {
    a.scale = a.alone_chi2 / dof_alone;
  }
  a.p_value = chi2_survival(a.delta_chi2 / a.scale, a.dof);
  return a;
}

/// Each dataset at the joint solution; the totals into `r`.
void report_datasets(const std::vector<Part>& parts, const std::vector<double>& x, JointFitResult* r) {
  double chi2 = 0.0;
  int measurements = 0;
  for (std::size_t d = 0; d < parts.size(); ++d) {
    const Part& p = parts[d];
    JointDataset& out = r->datasets[d];
    const std::array<double, kMaxFreeParams> theta = p.theta(x);
    const ResidualTable res = residual_table(p.model, theta.data(), p.prep.samples.data(), p.prep.size(),
                                             p.prep.sinkage_m.data(), nullptr, p.white());
    out.params = p.model.with(theta.data());
    out.channels = channel_reports(res, p.prep.samples, p.prep.source);
    out.rejected_samples = p.prep.rejected;
    out.samples_used = p.prep.size() - res.failed;
    out.samples_failed = res.failed;
    out.samples_without_channels = p.prep.without_channels;
    out.chi2 = res.chi2;
    out.measurements = res.measurements;
    chi2 += res.chi2;
    measurements += res.measurements;
  }
  r->dof = measurements - static_cast<int>(x.size());
  r->chi2_per_dof = r->dof > 0 ? chi2 / r->dof : 0.0;
}

void fill_params(const std::vector<Part>& parts, const JointPrior& prior, const std::vector<double>& x,
                 JointFitResult* r) {
  r->params.resize(x.size());
  for (std::size_t d = 0; d < parts.size(); ++d) {
    const Part& p = parts[d];
    for (int i = 0; i < p.model.free.size(); ++i) {
      const auto j = static_cast<std::size_t>(p.joint_index(i));
      const auto e = static_cast<Eigen::Index>(j);
      JointParam& out = r->params[j];
      out.id = p.model.free.id(i);
      out.dataset = p.slots[static_cast<std::size_t>(i)].shared ? -1 : static_cast<int>(d);
      out.value_si = x[j];
      out.std_si = r->posterior.std_si[e];
      out.prior_mean_si = prior.mean_si[e];
      out.prior_std_si = std::sqrt(prior.covariance_si(e, e));
      out.std_ratio = r->posterior.std_ratio[e];
      out.identifiable = r->posterior.identifiable[j];
    }
  }
}
}  // namespace

JointFitResult fit_joint(JointFitInput in, const BatchFitSettings& settings) {
  check_input(in);
  JointFitResult r;
  r.shared = in.shared;
  const std::vector<FitResult> alone = fit_alone(in, settings);
  int size = 0;
  std::vector<Part> parts = make_parts(&in, settings, &size);
  std::vector<double> x = joint_start(in, parts, alone, size);
  const JointPrior prior = joint_prior(in, parts, size);
  prepare_parts(&in, alone, x, settings, &parts);
  r.datasets.resize(parts.size());
  for (std::size_t d = 0; d < parts.size(); ++d) r.datasets[d].alone = alone[d];
  rewhiten(x, &parts);
  int successful_steps = 0;
  for (int pass = 0;; ++pass) {
    say(settings, "joint solve " + std::to_string(pass + 1) + " over " + std::to_string(parts.size()) + " datasets");
    const IterationObserver progress = detail::iteration_progress(settings, pass);
    r.solve = solve_joint(&parts, prior, in, settings.budget, &progress, &x);
    r.total_iterations += r.solve.iterations;
    successful_steps += r.solve.successful_steps;
    ++r.solves;
    bool again = false;
    for (Part& p : parts) {
      const std::array<double, kMaxFreeParams> theta = p.theta(x);
      const ResidualTable res = residual_table(p.model, theta.data(), p.prep.samples.data(), p.prep.size(),
                                               p.prep.sinkage_m.data(), nullptr, p.white());
      again |= pass < settings.robust_noise_passes && detail::update_robust_sigmas(p.prep.source, res, &p.prep.samples);
      again |= !p.whitening.empty() && pass < settings.input_noise_passes;
    }
    if (!again) break;
    rewhiten(x, &parts);
  }
  report_datasets(parts, x, &r);
  const MarginalQuadratic q = joint_quadratic(parts, x, size);
  const Posterior stated = joint_posterior(q.information, prior, parts, x, settings.accuracy);
  r.posterior = stated;
  const bool estimated = std::any_of(parts.begin(), parts.end(), [](const Part& p) {
    return std::any_of(p.prep.source.begin(), p.prep.source.end(),
                       [](NoiseSource s) { return s == NoiseSource::kRobustEstimate; });
  });
  if (estimated) r.covariance_kind = CovarianceKind::kResidualScaled;
  if (chi2_above_noise(r.chi2_per_dof * r.dof, r.dof)) {  // as fit_batch
    r.covariance_kind = CovarianceKind::kResidualScaled;
    r.covariance_scale = r.chi2_per_dof;
    r.posterior = joint_posterior(q.information / r.covariance_scale, prior, parts, x, settings.accuracy);
  }
  fill_params(parts, prior, x, &r);

  r.failure = detail::solve_failure(r.solve);
  const Eigen::VectorXd offset = Eigen::Map<const Eigen::VectorXd>(x.data(), size) - prior.mean_si;
  const Eigen::MatrixXd prior_info = prior.covariance_si.ldlt().solve(Eigen::MatrixXd::Identity(size, size));
  const GaussNewtonStep step = gauss_newton_step(q.gradient, stated, prior_info, offset);
  const bool out_of_budget = r.solve.termination == "NO_CONVERGENCE";
  if (r.failure.empty() && (out_of_budget || successful_steps == 0) && !step.near_optimum()) {
    r.failure = (out_of_budget ? "the joint solver ran out of its budget (" + std::to_string(r.solve.iterations) +
                                     " iterations)"
                               : "the joint solver reported " + r.solve.termination + " without leaving its start") +
                ", and one more Gauss-Newton step would move a parameter by " + std::to_string(step.largest_sigmas) +
                " posterior sigmas";
  }
  if (r.failure.empty() && !r.posterior.well_posed) {
    r.failure = "the joint posterior information is not positive definite: no sigma can be given";
  }
  r.failed = !r.failure.empty();
  if (r.failed) {
    for (JointParam& p : r.params) p.identifiable = false;
    // The agreement test compares the joint optimum with the alone ones: a
    // failed joint solve is at no optimum, so it has no verdict to give.
    r.agreement.untested_reason = "the joint fit failed (" + r.failure + ")";
  } else {
    r.agreement = agreement_test(parts, in, alone, prior, x, r.solve, settings.budget);
  }
  return r;
}

}  // namespace wtim::estimator
