// How much k_c, k_phi and n move from one set of plate trials to another:
// the prior a wheel fit should take from plate tests.
//
// One Bekker fit over all trials has a within-fit sigma from its residuals,
// which shrinks with every reading; the soil under the next wheel is not the
// soil under these plates, and trials of the same plate in the same box
// differ by far more (the CMU plates: the per-trial stiffness by +-30 %).
// So: every combination of one trial per plate width is fitted alone (a
// complete plate test, as a user would run it once), and the spread of those
// fits is the between-trial sigma.  The combinations share trials, so they
// are not independent draws; the spread is that of a one-trial-per-width
// calibration over these trials, not a confidence interval of the mean.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "wtim/lab/soil_test_data.h"

namespace wtim::lab {

struct PlateTrialSpread {
  int trials = 0;        ///< tests (`test` column) used
  int widths = 0;        ///< distinct plate widths
  int combinations = 0;  ///< fits of one trial per width that were results
  int failed = 0;        ///< combinations whose fit was not a result
  double k_c_mean = 0.0, k_c_std = 0.0;      ///< [N/m^(n+1)]
  double k_phi_mean = 0.0, k_phi_std = 0.0;  ///< [N/m^(n+2)]
  double n_mean = 0.0, n_std = 0.0;
  double correlation_kc_kphi = 0.0;
};

/// At most this many combinations are fitted (3 trials of 6 widths).
inline constexpr int kMaxTrialCombinations = 729;

/// Empty, with `why`, when there are fewer than two widths, a width with
/// fewer than two trials, a trial over several widths, readings without a
/// `test`, too many combinations, or fewer than two fits that are results.
std::optional<PlateTrialSpread> plate_trial_spread(const std::vector<PlateReading>& readings, std::string* why);

}  // namespace wtim::lab
