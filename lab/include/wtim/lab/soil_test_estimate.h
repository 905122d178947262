// What a soil-test fit reports for each parameter, in the shape of `wtim
// fit`'s params: value and std in config units (phi in deg), and whether the
// data determine it.  A parameter the tests cannot separate has no value.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "wtim/params.h"

namespace wtim::lab {

struct ParamEstimate {
  Param id{};
  std::optional<double> value;  ///< [config unit]; empty when not separable
  std::optional<double> std;    ///< one sigma [config unit]; empty when unknown
  bool identifiable = false;    ///< the data determine it (finite sigma, separable)
  std::string note;             ///< why not, when not
};

/// Where the residual sigma came from.
enum class SigmaSource { kColumn, kResiduals };
const char* sigma_source_name(SigmaSource s);

/// The goodness of a least-squares fit.
struct FitQuality {
  int readings = 0;
  std::vector<int> outlier_lines;  ///< the readings the robust fit set aside, by their line
  int dof = 0;                ///< inlier readings - fitted parameters
  double rms_Pa = 0.0;        ///< RMS of measured - fitted, over the inliers
  double chi2_per_dof = 0.0;  ///< with the column's sigma; 1 by construction for kResiduals
  SigmaSource sigma = SigmaSource::kResiduals;
  bool converged = false;
  std::string solver_message;
};

}  // namespace wtim::lab
