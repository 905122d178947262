// The single-wheel prediction the vehicle is compared with: drawbar pull per
// load DP/W over slip at the load-sinkage equilibrium (wtim::solve_equilibrium),
// and the steepest slope that this pull can hold, tan(slope) = max DP/W.
#pragma once

#include <vector>

#include "wtim/params.h"

namespace wtim::vehicle {

struct DrawbarPullPoint {
  double slip = 0;
  double dp_over_w = 0;  ///< F_x / F_z at equilibrium [-]
  double sinkage_m = 0;
  double torque_Nm = 0;
};

/// DP/W at `num_slips` slips evenly in [0, 1], each at its own equilibrium
/// sinkage for `load_N`.  Throws std::runtime_error if a solve fails.
std::vector<DrawbarPullPoint> drawbar_pull_curve(const Params<double>& p, const ModelOptions& opt, double load_N,
                                                 int num_slips);

struct SlopePrediction {
  double slope_rad = 0;       ///< atan(max DP/W) at the slope's own normal load
  double max_dp_over_w = 0;
  double slip_at_max = 0;
  double normal_load_N = 0;   ///< W cos(slope) per wheel
};

/// Max climbable slope for wheels each carrying `weight_per_wheel_N` (on the
/// level): on a slope theta the normal load is W cos(theta), so this solves
/// tan(theta) = max_s DP/W(W cos theta) by fixed-point iteration; the
/// maximum is firmware_lib's find_max_drawbar over slips in [0, 1], from a
/// grid of `num_slips`.  Throws std::runtime_error if a solve fails.
SlopePrediction predict_max_slope(const Params<double>& p, const ModelOptions& opt, double weight_per_wheel_N,
                                  int num_slips = 101);

}  // namespace wtim::vehicle
