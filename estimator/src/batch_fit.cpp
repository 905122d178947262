#include "wtim/estimator/batch_fit.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "fit_preparation.h"
#include "wtim/estimator/errors_in_variables.h"
#include "wtim/estimator/input_noise.h"
#include "wtim/estimator/multi_start.h"
#include "wtim/estimator/residual_stats.h"
#include "wtim/estimator/sandwich.h"
#include "wtim/estimator/slip_correlation.h"
#include "wtim/evaluator.h"
#include "wtim/io/status_message.h"

namespace wtim::estimator {

namespace {
using detail::iteration_progress;
using detail::say;
using detail::solve_failure;

void fill_ranges(const std::vector<FitSample>& samples, FitResult* r) {
  r->slip_min = r->load_min_N = 1e300;
  r->slip_max = r->load_max_N = -1e300;
  for (const FitSample& s : samples) {
    r->slip_min = std::min(r->slip_min, s.slip);
    r->slip_max = std::max(r->slip_max, s.slip);
    r->load_min_N = std::min(r->load_min_N, s.load_N);
    r->load_max_N = std::max(r->load_max_N, s.load_N);
  }
}
}  // namespace

std::string missing_data_reason(const std::vector<FitSample>& samples, int free_count) {
  if (samples.empty()) return "no samples: the data has no valid row";
  int with = 0, values = 0;
  for (const FitSample& s : samples) {
    with += s.present != 0 ? 1 : 0;
    values += s.channel_count();
  }
  if (with == 0) {
    return "all channels missing: no sample has drawbar_N, lateral_N, torque_Nm or sinkage_m (" +
           std::to_string(samples.size()) + " samples)";
  }
  const int needed = free_count + 1;
  if (with < needed || values < needed) {
    return "too few samples: " + std::to_string(with) + " samples with a measured channel (" + std::to_string(values) +
           " measured values); fitting " + std::to_string(free_count) + " parameters needs at least " +
           std::to_string(needed);
  }
  return "";
}

FitResult fit_batch(FitInput input, const BatchFitSettings& settings) {
  const FitModel model{input.model.params, input.model.options, input.free, settings.residual};
  std::array<double, kMaxFreeParams> theta{};
  for (int i = 0; i < input.free.size(); ++i) theta[static_cast<std::size_t>(i)] = input.model.params[input.free.id(i)];
  detail::PreparedSamples prep =
      detail::prepare_samples(std::move(input.samples), input.noise, model, theta.data(), settings);
  std::vector<FitSample>& samples = prep.samples;
  std::vector<double>& sinkage = prep.sinkage_m;
  const auto& source = prep.source;
  FitResult r;
  r.rejected_samples = std::move(prep.rejected);
  const int n = static_cast<int>(samples.size());
  if (settings.multi_start) {
    say(settings, "multi-start on a subsample");
    const std::array<double, kMaxFreeParams> best =
        best_start(model, input.prior, samples.data(), n, theta, {settings.multi_start_samples, settings.multi_start_iterations});
    if (best != theta) {
      theta = best;
      std::fill(sinkage.begin(), sinkage.end(), 0.0);  // re-seat at the new start
      initialise_sinkages(model, theta.data(), samples.data(), n, sinkage.data());
    }
  }
  r.free = input.free;
  r.prior = input.prior;
  r.samples_without_channels = prep.without_channels;
  // Input noise (input_noise.h): whitening only for the samples that state
  // it, and no storage at all when none does.
  const int with_input_noise = static_cast<int>(
      std::count_if(samples.begin(), samples.end(), [](const FitSample& s) { return s.has_input_noise(); }));
  std::vector<ResidualWhitening> whitening(with_input_noise > 0 ? samples.size() : 0);
  const ResidualWhitening* white = whitening.empty() ? nullptr : whitening.data();
  const auto rewhiten = [&] {
    if (whitening.empty()) return;
    r.samples_with_input_noise = whiten_window(model, theta.data(), samples.data(), n, sinkage.data(), whitening.data());
    r.input_noise_unresolved = with_input_noise - r.samples_with_input_noise;
  };
  rewhiten();
  int successful_steps = 0;
  for (int pass = 0;; ++pass) {
    say(settings, "solve " + std::to_string(pass + 1) + " over " + std::to_string(n) + " samples");
    const IterationObserver progress = iteration_progress(settings, pass);
    r.solve = solve_window(model, input.prior, settings.budget, samples.data(), n, theta.data(), sinkage.data(),
                           nullptr, &progress, white);
    r.total_iterations += r.solve.iterations;
    successful_steps += r.solve.successful_steps;
    ++r.solves;
    const ResidualTable res = residual_table(model, theta.data(), samples.data(), n, sinkage.data(), nullptr, white);
    const bool resigma = pass < settings.robust_noise_passes && detail::update_robust_sigmas(source, res, &samples);
    const bool rewhitened = white != nullptr && pass < settings.input_noise_passes;
    if (resigma || rewhitened) rewhiten();  // Sigma holds the channel sigmas too
    if (!resigma && !rewhitened) break;
  }
  // The exact reference, from the effective-variance solution.
  std::vector<LatentInputs> latent;
  if (settings.input_noise == InputNoiseMethod::kErrorsInVariables && white != nullptr) {
    say(settings, "errors-in-variables solve over " + std::to_string(n) + " samples");
    latent = initial_latents(samples.data(), n, sinkage.data());
    r.solve = solve_errors_in_variables(model, input.prior, settings.budget, samples.data(), n, theta.data(), &latent);
    r.total_iterations += r.solve.iterations;
    successful_steps += r.solve.successful_steps;
    ++r.solves;
    r.input_noise_method = InputNoiseMethod::kErrorsInVariables;
  }
  const bool eiv = !latent.empty();
  // The channels' residuals at the latent inputs, the input priors' in chi2.
  std::vector<FitSample> at_latent;
  if (eiv) {
    at_latent = samples;
    for (int i = 0; i < n; ++i) {
      const LatentInputs& z = latent[static_cast<std::size_t>(i)];
      sinkage[static_cast<std::size_t>(i)] = z[0];
      at_latent[static_cast<std::size_t>(i)].slip = z[1];
      at_latent[static_cast<std::size_t>(i)].slip_angle_rad = z[2];
      at_latent[static_cast<std::size_t>(i)].load_N = z[3];
    }
  }
  ResidualTable res = residual_table(model, theta.data(), eiv ? at_latent.data() : samples.data(), n, sinkage.data(),
                                     nullptr, eiv ? nullptr : white);
  if (eiv) res.chi2 = eiv_chi2(model, samples.data(), n, theta.data(), latent).chi2;
  r.params = model.with(theta.data());
  r.samples_used = n - res.failed;
  r.samples_failed = res.failed;
  r.max_equilibrium_error_N = res.max_equilibrium_error_N;
  r.chi2_per_dof = res.chi2_per_dof(input.free.size());
  r.dof = res.measurements - input.free.size();
  r.channels = channel_reports(res, samples, source);
  const double tau = input.noise.input.slip_correlation_time_s;
  const bool correlated = tau > 0.0 && white != nullptr && !eiv;
  const MarginalQuadratic q =
      eiv ? eiv_marginal_quadratic(model, samples.data(), n, theta.data(), latent)
          : marginal_quadratic(model, samples.data(), n, theta.data(), sinkage.data(), nullptr, white,
                               settings.sandwich && !correlated, correlated);
  Posterior stated = analyse_posterior(q.information, input.prior, input.free, theta.data(), settings.accuracy);
  // A slip error shared by neighbouring samples (slip_correlation.h): the
  // covariance of independent samples, widened by the stated correlation.
  // It replaces the HAC sandwich: stacked on it, the HAC (used wherever its
  // noisy estimate exceeds) over-covered, 1 sigma 78-95 % at rho 0.9 where
  // the stated correlation alone gives 63-74 % (bench_calibration, 100 seeds).
  Eigen::MatrixXd slip_meat;
  if (correlated) {
    slip_meat = correlated_slip_meat(samples.data(), n, q.slip_scores.data(), input.free.size(), tau);
    const Eigen::MatrixXd c = with_correlated_slip(stated.covariance_si, slip_meat, 1.0);
    r.slip_correlation_ratio = (c.diagonal().array() / stated.covariance_si.diagonal().array()).maxCoeff();
    stated = with_covariance(stated, c, input.prior, input.free, theta.data(), settings.accuracy);
  }
  r.slip_correlation_time_s = correlated ? tau : 0.0;
  r.posterior = stated;
  // A covariance says what it rests on.  Residuals wider than the stated
  // noise allow (outside chi2's central 99.8 %) mean the noise, or the model,
  // is worse than stated: the data weigh less, by chi2/dof.  Residuals
  // narrower than stated are left alone (the sigmas stay conservative).
  const bool estimated = std::any_of(source.begin(), source.end(),
                                     [](NoiseSource s) { return s == NoiseSource::kRobustEstimate; });
  if (estimated) r.covariance_kind = CovarianceKind::kResidualScaled;
  if (chi2_above_noise(r.chi2_per_dof * r.dof, r.dof)) {
    r.covariance_kind = CovarianceKind::kResidualScaled;
    r.covariance_scale = r.chi2_per_dof;
    r.posterior =
        analyse_posterior(q.information / r.covariance_scale, input.prior, input.free, theta.data(), settings.accuracy);
    if (correlated) {
      r.posterior = with_covariance(r.posterior, with_correlated_slip(r.posterior.covariance_si, slip_meat, r.covariance_scale),
                                    input.prior, input.free, theta.data(), settings.accuracy);
    }
  }
  // Errors shared by neighbouring rows (a slip error that drifts along the
  // sweep) make the information overstate the data: the sandwich says so.
  if (q.scores.rows() == n) {
    // The bread is the covariance at the stated noise: the scores carry the
    // residuals' own size, so a residual-scaled bread counted chi2/dof twice
    // more (a fit at chi2/dof 9 reported sigmas 9x too wide).  The sandwich
    // must still exceed what is reported without it, scaled or not.
    const Sandwich hac = sandwich_covariance(stated.covariance_si, input.prior, q.scores.data(), n, input.free.size(),
                                             &r.posterior.covariance_si);
    r.sandwich_bandwidth = hac.bandwidth;
    r.sandwich_ratio = hac.largest_ratio;
    if (hac.used) {
      r.covariance_kind = CovarianceKind::kSandwich;
      r.posterior = with_covariance(r.posterior, hac.covariance_si, input.prior, input.free, theta.data(),
                                    settings.accuracy);
    }
  }
  fill_ranges(samples, &r);
  r.failure = solve_failure(r.solve);
  // Ceres' CONVERGENCE rests on the relative change of the cost, which one
  // absurd cell can dominate (a drawbar pull of FLT_MAX: CONVERGENCE at the
  // start, no step taken).  When the solve never left its start, the
  // gradient there says whether the start is an optimum.  (Only then: after
  // steps under a misfit, with many residuals in Huber's linear part, the
  // Gauss-Newton model over-predicts the step a converged solve has left.)
  const GaussNewtonStep step = gauss_newton_step(q.gradient, stated, input.prior, theta.data());
  // A solve that ran out of its budget is judged by the same test (as the
  // online estimator's budgeted solves).
  const bool out_of_budget = r.solve.termination == "NO_CONVERGENCE";
  if (r.failure.empty() && (out_of_budget || successful_steps == 0) && !step.near_optimum()) {
    r.failure = (out_of_budget ? "the solver ran out of its budget (" + std::to_string(r.solve.iterations) + " iterations)"
                               : "the solver reported " + r.solve.termination + " without leaving its start") +
                ", and one more Gauss-Newton step would move " + param_info(input.free.id(step.largest)).path + " by " +
                std::to_string(step.largest_sigmas) + " posterior sigmas";
  }
  if (r.failure.empty() && !r.posterior.well_posed) {
    r.failure = "the posterior information is not positive definite (smallest normalised eigenvalue " +
                std::to_string(r.posterior.eigenvalues.minCoeff()) + ", 1 = the prior alone): no sigma can be given";
  }
  r.failed = !r.failure.empty();
  if (r.failed) std::fill(r.posterior.identifiable.begin(), r.posterior.identifiable.end(), false);  // nothing identified
  return r;
}

}  // namespace wtim::estimator
