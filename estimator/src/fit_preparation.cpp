#include "fit_preparation.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "wtim/evaluator.h"
#include "wtim/io/status_message.h"

namespace wtim::estimator::detail {

namespace {
/// The samples with a measured channel, and their indices in `samples`.
std::vector<FitSample> with_channels(const std::vector<FitSample>& samples, std::vector<int>* index) {
  std::vector<FitSample> out;
  const auto kept = static_cast<std::size_t>(
      std::count_if(samples.begin(), samples.end(), [](const FitSample& s) { return s.present != 0; }));
  out.reserve(kept);  // no doubling slack: at 10^5 rows it was a fifth of the fit's memory
  index->reserve(kept);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].present == 0) continue;
    out.push_back(samples[i]);
    index->push_back(static_cast<int>(i));
  }
  return out;
}

/// Leaves out the samples the model cannot evaluate at theta (an invalid
/// state, such as a 90 deg slip angle under longitudinal slip), with their
/// reasons: Ceres stops with FAILURE at iteration 0 when any residual
/// cannot be evaluated at the start.
void reject_unevaluable(const FitModel& m, const double* theta, PreparedSamples* prep) {
  const Params<double> p = m.with(theta);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < prep->samples.size(); ++i) {
    const FitSample& s = prep->samples[i];
    WheelOutput<double> out;
    const Status st = evaluate_at_sinkage(p, m.options, prep->sinkage_m[i], s.slip, s.slip_angle_rad, &out);
    if (!st.ok()) {
      prep->rejected.push_back({prep->index[i], status_message(st)});
      continue;
    }
    prep->samples[kept] = s;
    prep->sinkage_m[kept] = prep->sinkage_m[i];
    prep->index[kept] = prep->index[i];
    ++kept;
  }
  prep->samples.resize(kept);
  prep->sinkage_m.resize(kept);
  prep->index.resize(kept);
}
}  // namespace

PreparedSamples prepare_samples(std::vector<FitSample> given, const NoiseConfig& noise, const FitModel& model,
                                const double* theta, const BatchFitSettings& settings) {
  if (static_cast<long long>(given.size()) > settings.max_rows) {
    throw FitError(std::to_string(given.size()) + " rows exceed [fit] max_rows = " +
                   std::to_string(settings.max_rows) + ": raise it, or thin the data");
  }
  const std::string missing = missing_data_reason(given, model.free.size());
  if (!missing.empty()) throw FitError(missing);
  PreparedSamples prep;
  prep.samples = with_channels(given, &prep.index);
  const int samples_given = static_cast<int>(given.size());
  std::vector<FitSample>().swap(given);  // `prep.samples` is what the fit uses
  prep.source = resolve_noise(noise, provisional_sigmas(prep.samples), &prep.samples);
  prep.sinkage_m.assign(prep.samples.size(), 0.0);
  say(settings, std::to_string(prep.samples.size()) + " samples: equilibrium sinkages at the start");
  initialise_sinkages(model, theta, prep.samples.data(), prep.size(), prep.sinkage_m.data());
  reject_unevaluable(model, theta, &prep);
  const std::string left = missing_data_reason(prep.samples, model.free.size());
  if (!left.empty()) {
    throw FitError(left + " after " + std::to_string(prep.rejected.size()) +
                   " samples the model cannot evaluate were left out" +
                   (prep.rejected.empty() ? "" : " (the first: " + prep.rejected.front().reason + ")"));
  }
  prep.without_channels = samples_given - prep.size() - static_cast<int>(prep.rejected.size());
  return prep;
}

bool update_robust_sigmas(const std::array<NoiseSource, kNumChannels>& source, const ResidualTable& res,
                          std::vector<FitSample>* samples) {
  bool any = false;
  for (int c = 0; c < kNumChannels; ++c) {
    const auto i = static_cast<std::size_t>(c);
    if (source[i] != NoiseSource::kRobustEstimate) continue;
    const double sigma = robust_sigma(res.raw[i]);
    if (sigma > 0.0) {
      assign_sigma(c, sigma, samples);
      any = true;
    }
  }
  return any;
}

IterationObserver iteration_progress(const BatchFitSettings& settings, int pass) {
  if (!settings.progress) return {};
  auto last = std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [&settings, last, pass](int iteration, double cost) {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - *last).count() < settings.progress_period_s) return;
    *last = now;
    settings.progress("solve " + std::to_string(pass + 1) + ", iteration " + std::to_string(iteration) + ", cost " +
                      std::to_string(cost));
  };
}

std::string solve_failure(const SolveOutcome& o) {
  if (o.termination == "FAILURE") return "the solver failed: " + o.message;
  if (o.termination == "NO_CONVERGENCE") return "";  // judged by its gradient (fit_batch)
  if (!o.converged) return "the solver stopped without converging (" + o.termination + "): " + o.message;
  return "";
}

void say(const BatchFitSettings& settings, const std::string& what) {
  if (settings.progress) settings.progress(what);
}

}  // namespace wtim::estimator::detail
