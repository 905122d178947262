// `wtim diagnose --reference FIT.json`: the soil of a reference fit, with its
// covariance, as the prior of another wheel's fits (issue 15, item 3).  The
// testbed user calibrates the soil on one wheel; the lab then looks for what
// differs on the next one, with the soil it already knows.
//
// From FIT.json (the JSON of `wtim fit`): `free` (the parameter paths, in
// order), `params[path].value` and `.std` (config units) and `correlation`.
// Every free parameter of a fit that the reference also fitted gets the
// reference's value as its mean and, jointly with the others, the
// reference's covariance; the rest keep the prior `base` gives them.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "wtim/api/config_priors.h"

namespace wtim::api {

struct ReferenceFit {
  std::string path;
  std::vector<Param> params;
  std::vector<double> mean_si;
  Eigen::MatrixXd covariance_si;
};

/// Reads and checks a reference fit; throws RequestError naming the file and
/// what is wrong (not a fit, a failed fit, a parameter it does not know, a
/// covariance that is not positive definite).
ReferenceFit read_reference_fit(const std::string& path);
ReferenceFit reference_fit_from_json(const nlohmann::json& fit, const std::string& path);

/// `base`'s priors, with the reference's soil where the free set shares it.
PriorFunction with_reference(const ReferenceFit& reference, PriorFunction base);

}  // namespace wtim::api
