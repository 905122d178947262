#include "wtim/lab/plate_trial_spread.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "wtim/lab/plate_sinkage_fit.h"
#include "wtim/lab/soil_test_report.h"

namespace wtim::lab {

namespace {

struct Trial {
  double width_m = 0.0;
  std::vector<PlateReading> readings;
};

/// The trials of each distinct width (plate_sinkage_fit.h's rule), widths
/// ascending; empty with `why` when there are not two of every width.
std::vector<std::vector<const Trial*>> trials_by_width(const std::vector<PlateReading>& readings,
                                                       const std::map<std::string, Trial>& trials, std::string* why) {
  const std::vector<double> widths = distinct_widths(readings);
  if (widths.size() < 2) {
    *why = "one plate width: k_c and k_phi do not separate, and nothing varies between trials of a fit";
    return {};
  }
  std::vector<std::vector<const Trial*>> out(widths.size());
  for (const auto& [name, t] : trials) out[static_cast<std::size_t>(width_group(widths, t.width_m))].push_back(&t);
  for (std::size_t g = 0; g < out.size(); ++g) {
    if (out[g].size() < 2) {
      *why = "plate width " + std::to_string(widths[g]) + " m has " + std::to_string(out[g].size()) +
             " trial: a spread between trials needs two of every width";
      return {};
    }
  }
  return out;
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double covariance_of(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = mean_of(a), mb = mean_of(b);
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - ma) * (b[i] - mb);
  return s / static_cast<double>(a.size() - 1);
}

}  // namespace

std::optional<PlateTrialSpread> plate_trial_spread(const std::vector<PlateReading>& readings, std::string* why) {
  std::map<std::string, Trial> trials;
  for (const PlateReading& r : readings) {
    if (r.test.empty()) {
      *why = "readings without a `test` name: the trials cannot be told apart (line " + std::to_string(r.line) + ")";
      return std::nullopt;
    }
    Trial& t = trials[r.test];
    if (!t.readings.empty() && std::abs(r.plate_width_m - t.width_m) > (kDistinctWidthRatio - 1.0) * t.width_m) {
      *why = "test '" + r.test + "' has plates of " + std::to_string(t.width_m) + " and " +
             std::to_string(r.plate_width_m) + " m: one trial is one plate";
      return std::nullopt;
    }
    t.width_m = r.plate_width_m;
    t.readings.push_back(r);
  }
  const std::vector<std::vector<const Trial*>> groups = trials_by_width(readings, trials, why);
  if (groups.empty()) return std::nullopt;
  long total = 1;
  for (const auto& g : groups) total *= static_cast<long>(g.size());
  if (total > kMaxTrialCombinations) {
    *why = std::to_string(total) + " combinations of one trial per width, more than " +
           std::to_string(kMaxTrialCombinations);
    return std::nullopt;
  }
  PlateTrialSpread s;
  s.trials = static_cast<int>(trials.size());
  s.widths = static_cast<int>(groups.size());
  std::vector<double> kc, kphi, n;
  std::vector<std::size_t> pick(groups.size(), 0);
  for (long c = 0; c < total; ++c) {
    std::vector<PlateReading> rs;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      const std::vector<PlateReading>& t = groups[g][pick[g]]->readings;
      rs.insert(rs.end(), t.begin(), t.end());
    }
    try {
      const PlateSinkageFit f = fit_plate_sinkage(rs);
      // A combination is a result by the whole run's own rule: converged,
      // and inside the physical bounds (implausible_results).
      SoilTestReport one;
      one.plate = f;
      if (implausible_results(one).empty() && f.k_c.value && f.k_phi.value && f.n.value) {
        kc.push_back(*f.k_c.value);
        kphi.push_back(*f.k_phi.value);
        n.push_back(*f.n.value);
      } else {
        ++s.failed;
      }
    } catch (const std::invalid_argument&) {
      ++s.failed;
    }
    for (std::size_t g = 0; g < groups.size() && ++pick[g] == groups[g].size(); ++g) pick[g] = 0;  // odometer
  }
  s.combinations = static_cast<int>(kc.size());
  if (s.combinations < 2) {
    *why = std::to_string(s.combinations) + " of " + std::to_string(total) + " combinations gave a fit";
    return std::nullopt;
  }
  s.k_c_mean = mean_of(kc), s.k_phi_mean = mean_of(kphi), s.n_mean = mean_of(n);
  s.k_c_std = std::sqrt(covariance_of(kc, kc));
  s.k_phi_std = std::sqrt(covariance_of(kphi, kphi));
  s.n_std = std::sqrt(covariance_of(n, n));
  s.correlation_kc_kphi = s.k_c_std > 0.0 && s.k_phi_std > 0.0 ? covariance_of(kc, kphi) / (s.k_c_std * s.k_phi_std) : 0.0;
  return s;
}

}  // namespace wtim::lab
