#include "wtim/lab/model_selection.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <utility>

namespace wtim::lab {

namespace {
constexpr double kBoundRelTol = 1e-6;  ///< a fitted value this close to a fit bound sits at it
constexpr double kClassBoxSigmas = 2.0;

std::string range_text(const Range& r, double config_to_si) {
  std::ostringstream o;
  o << "[" << r.lower / config_to_si << ", " << r.upper / config_to_si << "]";
  return o.str();
}

bool inside_class_box(const estimator::SoilClass& c, const ModelConfig& m, const std::vector<Param>& soil) {
  for (Param p : soil) {
    const estimator::SoilValue* v = c.find(p);
    if (v == nullptr) return false;  // the class says nothing of it
    if (std::abs(m.params[p] - v->value_si) > kClassBoxSigmas * v->std_si) return false;
  }
  return true;
}
}  // namespace

std::vector<int> design_groups(const std::vector<estimator::FitSample>& samples, const std::vector<int>& labels) {
  std::vector<int> out(samples.size());
  if (labels.size() == samples.size()) {
    std::map<int, int> ids;
    for (std::size_t i = 0; i < samples.size(); ++i) out[i] = ids.emplace(labels[i], ids.size()).first->second;
    return out;
  }
  std::map<std::pair<long, long>, int> ids;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::pair<long, long> key{std::lround(samples[i].slip * 100.0),
                                    std::lround(samples[i].slip_angle_rad / kDegToRad * 10.0)};
    out[i] = ids.emplace(key, static_cast<int>(ids.size())).first->second;
  }
  return out;
}

std::vector<int> group_folds(const std::vector<int>& groups, int folds, unsigned seed) {
  const int n = groups.empty() ? 0 : *std::max_element(groups.begin(), groups.end()) + 1;
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937 rng(seed);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<int> fold_of_group(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) fold_of_group[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])] = i % folds;
  std::vector<int> fold(groups.size());
  for (std::size_t i = 0; i < groups.size(); ++i) fold[i] = fold_of_group[static_cast<std::size_t>(groups[i])];
  return fold;
}

void HeldOut::resize(int groups) {
  const auto g = static_cast<std::size_t>(groups);
  sq_z.assign(g, 0.0);
  n.assign(g, 0);
  for (int c = 0; c < kNumChannels; ++c) {
    sq_z_channel[static_cast<std::size_t>(c)].assign(g, 0.0);
    n_channel[static_cast<std::size_t>(c)].assign(g, 0);
  }
}

namespace {
const std::vector<double>& sums(const HeldOut& h, int channel) {
  return channel < 0 ? h.sq_z : h.sq_z_channel[static_cast<std::size_t>(channel)];
}
const std::vector<int>& counts(const HeldOut& h, int channel) {
  return channel < 0 ? h.n : h.n_channel[static_cast<std::size_t>(channel)];
}
}  // namespace

double held_out_score(const HeldOut& h, int channel) {
  const std::vector<double>& s = sums(h, channel);
  const std::vector<int>& n = counts(h, channel);
  const double total = std::accumulate(s.begin(), s.end(), 0.0);
  const int count = std::accumulate(n.begin(), n.end(), 0);
  return count > 0 ? std::sqrt(total / count) : 0.0;
}

double paired_score_se(const HeldOut& a, const HeldOut& b, int channel) {
  const std::vector<double>& sa = sums(a, channel);
  const std::vector<double>& sb = sums(b, channel);
  const std::vector<int>& na = counts(a, channel);
  // Groups both models evaluated the same measurements of: the paired units.
  std::vector<double> d;
  int measurements = 0;
  for (std::size_t g = 0; g < sa.size() && g < sb.size(); ++g) {
    if (na[g] == 0 || counts(b, channel)[g] != na[g]) continue;
    d.push_back(sa[g] - sb[g]);
    measurements += na[g];
  }
  const auto groups = static_cast<double>(d.size());
  if (d.size() < 2 || measurements == 0) return 0.0;
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / groups;
  double var = 0.0;
  for (double x : d) var += (x - mean) * (x - mean);
  var /= groups - 1.0;
  // SE of the difference of the mean z^2 (a sum over groups / measurements).
  const double se_mean_sq = std::sqrt(groups * var) / measurements;
  const double scale = held_out_score(a, channel) + held_out_score(b, channel);
  return scale > 0.0 ? se_mean_sq / scale : 0.0;
}

const char* scoring_sigma_source_name(ScoringSigmaSource s) {
  switch (s) {
    case ScoringSigmaSource::kStated: return "stated";
    case ScoringSigmaSource::kRepeatScatter: return "repeat_scatter";
    case ScoringSigmaSource::kBestCandidateResiduals: return "best_candidate_residuals";
    case ScoringSigmaSource::kNone: break;
  }
  return "none";
}

RepeatScatter repeat_scatter(const std::vector<estimator::FitSample>& samples, const std::vector<int>& groups) {
  RepeatScatter r;
  for (int c = 0; c < kNumChannels; ++c) {
    std::map<int, std::pair<double, int>> mean;  // group -> (sum, n)
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (!samples[i].has(c)) continue;
      auto& m = mean[groups[i]];
      m.first += samples[i].value[static_cast<std::size_t>(c)];
      ++m.second;
    }
    double ss = 0.0;
    int dof = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      if (!samples[i].has(c)) continue;
      const auto& m = mean[groups[i]];
      if (m.second < 2) continue;
      const double dev = samples[i].value[static_cast<std::size_t>(c)] - m.first / m.second;
      ss += dev * dev;
    }
    for (const auto& [g, m] : mean) dof += std::max(0, m.second - 1);
    r.dof[static_cast<std::size_t>(c)] = dof;
    r.sigma[static_cast<std::size_t>(c)] = dof > 0 ? std::sqrt(ss / dof) : 0.0;
  }
  return r;
}

std::vector<Implausibility> implausibilities(const ModelConfig& fitted, const std::vector<Param>& free,
                                              const estimator::SoilLibrary* library, const std::string& prior_class,
                                              const std::vector<bool>* identifiable) {
  std::vector<Implausibility> out;
  std::vector<Param> soil;
  for (std::size_t i = 0; i < free.size(); ++i) {
    const Param p = free[i];
    const ParamInfo& info = param_info(p);
    const double v = fitted.params[p];
    const double scale = std::max(std::abs(info.bounds.upper), std::abs(info.bounds.lower));
    const bool at_bound =
        std::abs(v - info.bounds.lower) <= kBoundRelTol * scale || std::abs(v - info.bounds.upper) <= kBoundRelTol * scale;
    const bool pinned = identifiable == nullptr || i >= identifiable->size() || (*identifiable)[i];
    if (at_bound && pinned) {
      out.push_back({info.path, v / info.config_to_si, "at its fit bound " + range_text(info.bounds, info.config_to_si)});
    } else if (!info.plausible.contains(v)) {
      out.push_back({info.path, v / info.config_to_si, "plausible " + range_text(info.plausible, info.config_to_si)});
    }
    if (std::string(info.path).rfind("soil.", 0) == 0) soil.push_back(p);
  }
  if (library == nullptr || soil.empty()) return out;
  bool inside = false, any_class = false;
  for (const estimator::SoilClass& c : library->classes()) {
    if (!prior_class.empty() && c.id != prior_class) continue;
    any_class = true;
    if (inside_class_box(c, fitted, soil)) {
      inside = true;
      break;
    }
  }
  if (any_class && !inside) {
    out.push_back({"soil", 0.0,
                   prior_class.empty() ? "inside one soils.toml class's box (each value +- 2 sigma), jointly"
                                       : "inside the box of class '" + prior_class + "' (each value +- 2 sigma)"});
  }
  return out;
}

}  // namespace wtim::lab
