// Gaussian priors on the free parameters, in SI units.  Weak by default: they
// make the information matrix invertible, so that a direction the data cannot
// see gets the prior's (wide) sigma instead of a pseudo-inverse's small one.
#pragma once

#include <array>
#include <string>

#include "wtim/estimator/free_parameters.h"

namespace wtim::estimator {

struct Prior {
  std::array<double, kMaxFreeParams> mean_si{};
  std::array<double, kMaxFreeParams> std_si{};
  std::string source;  ///< "weak default", "config [priors]", "soils.toml class <id>"
};

/// The weak default sigma of a parameter around `value_si`: the parameter
/// table's prior width (c 2 kPa or 100 %, phi 10 deg, K 1 cm or 100 %, others
/// 100 % or 1/1000 of the bounds).
double weak_prior_std(Param id, double value_si);

/// Weak priors centred on the start values of `params`.
Prior weak_prior(const FreeParameters& free, const Params<double>& params);

}  // namespace wtim::estimator
