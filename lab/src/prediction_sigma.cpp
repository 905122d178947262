#include "wtim/lab/prediction_sigma.h"

#include <cmath>

namespace wtim::lab {

namespace {
/// The difference step, in units of each parameter's own sigma.
constexpr double kStepInSigmas = 0.1;
constexpr double kUnknown = -1.0;
}  // namespace

std::vector<ChannelArray> prediction_sigma(const ModelConfig& model, const estimator::FreeParameters& free,
                                           const Eigen::MatrixXd& covariance_si,
                                           const std::vector<estimator::FitSample>& samples,
                                           const std::vector<SampleEvaluation>& at) {
  ChannelArray unknown;
  unknown.fill(kUnknown);
  std::vector<ChannelArray> out(samples.size(), unknown);
  const int k = free.size();
  if (covariance_si.rows() != k || covariance_si.cols() != k || !covariance_si.allFinite()) return out;
  // gradient[i](row, c): d prediction / d theta_i
  std::vector<std::vector<ChannelArray>> gradient(static_cast<std::size_t>(k));
  std::vector<bool> usable(samples.size(), true);
  for (std::size_t r = 0; r < samples.size(); ++r) usable[r] = r < at.size() && at[r].ok();
  for (int i = 0; i < k; ++i) {
    const double sd = std::sqrt(covariance_si(i, i));
    if (!(sd > 0.0)) return out;
    const double h = kStepInSigmas * sd;
    ModelConfig plus = model, minus = model;
    plus.params[free.id(i)] += h;
    minus.params[free.id(i)] -= h;
    const std::vector<SampleEvaluation> ep = evaluate_samples(plus, samples), em = evaluate_samples(minus, samples);
    std::vector<ChannelArray>& g = gradient[static_cast<std::size_t>(i)];
    g.resize(samples.size());
    for (std::size_t r = 0; r < samples.size(); ++r) {
      if (!ep[r].ok() || !em[r].ok()) {
        usable[r] = false;
        continue;
      }
      for (std::size_t c = 0; c < kNumChannels; ++c) g[r][c] = (ep[r].predicted[c] - em[r].predicted[c]) / (2.0 * h);
    }
  }
  for (std::size_t r = 0; r < samples.size(); ++r) {
    if (!usable[r]) continue;
    for (std::size_t c = 0; c < kNumChannels; ++c) {
      Eigen::VectorXd g(k);
      for (int i = 0; i < k; ++i) g[i] = gradient[static_cast<std::size_t>(i)][r][c];
      const double v = g.dot(covariance_si * g);
      out[r][c] = std::sqrt(std::max(v, 0.0));
    }
  }
  return out;
}

}  // namespace wtim::lab
