// Which model parameters a fit frees, named by their dotted config paths
// (`soil.cohesion`) or by the short forms c, phi and K, with the physical
// bounds the solver keeps them inside.
//
// Values inside the estimator are SI (phi in rad); the edges (JSON, config,
// priors) use the config's units through kParamInfo's config_to_si factor.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "wtim/params.h"

namespace wtim::estimator {

/// The largest number of parameters one fit frees.  The cost functions are
/// compiled for 1..kMaxFreeParams, so the Jet size is known at compile time.
constexpr int kMaxFreeParams = 6;

/// The default of `--free`.  Short forms: c, phi, K (Janosi), K_w (Wong), n, k_c and k_phi.
inline constexpr const char* kDefaultFreeList = "c,phi,K";

/// Closed interval of physically meaningful SI values of one parameter.
using Bounds = Range;

/// Physical bounds of a parameter in SI units (phi in rad): the parameter
/// table's (params.h, or the effect module's kParams).
inline Bounds physical_bounds(Param id) { return param_info(id).bounds; }

class FreeParameters {
 public:
  /// Parses "c,phi,K" or "soil.cohesion,model.theta_m.0".  Throws
  /// std::invalid_argument naming an unknown or repeated name, or too many,
  /// after `what`: the flag or key the list came from.
  static FreeParameters parse(const std::string& list, const std::string& what = "--free");
  static FreeParameters of(const std::vector<Param>& ids, const std::string& what = "--free");

  int size() const { return static_cast<int>(ids_.size()); }
  Param id(int i) const { return ids_[static_cast<std::size_t>(i)]; }
  const std::vector<Param>& ids() const { return ids_; }
  const char* path(int i) const { return param_info(id(i)).path; }
  /// Index of `p` among the free parameters, or -1.
  int index_of(Param p) const;

 private:
  std::vector<Param> ids_;
};

/// The parameters of `free` that `patterns` names, in free's order: a
/// comma list of short forms, dotted paths, or prefixes ending in ".*"
/// ("soil.*": every free soil parameter).  Throws std::invalid_argument,
/// after `what`, for an item that names no free parameter.
FreeParameters select_free(const FreeParameters& free, const std::string& patterns, const std::string& what);

/// Resolves a short form (c, phi, K, K_w, n, k_c, k_phi) or a dotted path.
/// False if unknown.
bool resolve_param_name(const std::string& name, Param* out);

}  // namespace wtim::estimator
