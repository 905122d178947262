// The slip of maximum drawbar pull, DP = F_x at F_z = W: one search for
// everyone who needs it (the estimator's traction feed-forward, the
// vehicle's slope prediction), so that none keeps a copy.
//
// DP(s) is smooth and, on the soils here, unimodal between its rise from 0
// and its plateau, but not everywhere concave: a grid locates the best
// bracket, and a golden-section search refines inside it.  Golden section
// rather than Brent's parabolic step: each DP is one equilibrium solve, the
// search needs ~25 of them to 1e-5 in slip, and it stays free of heap and
// exceptions, like the rest of firmware_lib.
#pragma once

#include <cmath>

#include "wtim/equilibrium.h"

namespace wtim {

struct MaxDrawbarSearch {
  int grid_points = 33;          ///< slips tried on [slip_from, slip_to], ends included (>= 2)
  double slip_tolerance = 1e-5;  ///< golden section stops when the bracket is this narrow
};

struct DrawbarPeak {
  double slip = 0.0;       ///< [-] where DP is largest
  double drawbar_N = 0.0;  ///< [N] DP there
  /// The grid's best slip was an end of the range: the maximum may lie
  /// outside it, and `slip` is that end, unrefined.
  bool at_range_edge = false;
  int equilibrium_solves = 0;
};

namespace detail {

inline Status drawbar_at(const Params<double>& p, const ModelOptions& opt, double load_N, double slip,
                         double slip_angle_rad, int* solves, double* drawbar_N) {
  EquilibriumResult eq;
  const Status st = solve_equilibrium(p, opt, load_N, slip, slip_angle_rad, EquilibriumSettings{}, &eq);
  ++*solves;
  *drawbar_N = eq.output.wrench.force_N.x();
  return st;
}

/// Golden-section search for the maximum of DP on [a, b]; *best = the
/// middle of the final bracket.
inline Status golden_section_max(const Params<double>& p, const ModelOptions& opt, double load_N, double slip_angle_rad,
                                 double a, double b, double tolerance, int* solves, double* best) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = 0.0, f2 = 0.0;
  Status st = drawbar_at(p, opt, load_N, x1, slip_angle_rad, solves, &f1);
  if (st.ok()) st = drawbar_at(p, opt, load_N, x2, slip_angle_rad, solves, &f2);
  while (st.ok() && b - a > tolerance) {
    if (f1 > f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      st = drawbar_at(p, opt, load_N, x1, slip_angle_rad, solves, &f1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      st = drawbar_at(p, opt, load_N, x2, slip_angle_rad, solves, &f2);
    }
  }
  *best = 0.5 * (a + b);
  return st;
}

}  // namespace detail

/// The slip in [slip_from, slip_to] of maximum DP at `load_N` and
/// `slip_angle_rad`, and that DP.  Any failed equilibrium fails the search
/// with its Status.
inline Status find_max_drawbar(const Params<double>& p, const ModelOptions& opt, double load_N, double slip_from,
                               double slip_to, double slip_angle_rad, const MaxDrawbarSearch& search,
                               DrawbarPeak* out) {
  *out = DrawbarPeak{};
  if (!(search.grid_points >= 2)) {
    return make_status(StatusCode::kInvalidInput, "grid_points", search.grid_points, "must be >= 2");
  }
  if (!(std::isfinite(slip_from) && std::isfinite(slip_to) && slip_to > slip_from)) {
    return make_status(StatusCode::kInvalidInput, "slip_to", slip_to, "must be finite and > slip_from");
  }
  const int n = search.grid_points;
  const double step = (slip_to - slip_from) / (n - 1);
  int best_i = 0;
  double best = -HUGE_VAL;
  for (int i = 0; i < n; ++i) {
    double dp = 0.0;
    const Status st = detail::drawbar_at(p, opt, load_N, slip_from + step * i, slip_angle_rad, &out->equilibrium_solves, &dp);
    if (!st.ok()) return st;
    if (dp > best) {
      best = dp;
      best_i = i;
    }
  }
  out->slip = slip_from + step * best_i;
  out->drawbar_N = best;
  out->at_range_edge = best_i == 0 || best_i == n - 1;
  if (out->at_range_edge) return Status::Ok();
  Status st = detail::golden_section_max(p, opt, load_N, slip_angle_rad, out->slip - step, out->slip + step,
                                         search.slip_tolerance, &out->equilibrium_solves, &out->slip);
  if (st.ok()) st = detail::drawbar_at(p, opt, load_N, out->slip, slip_angle_rad, &out->equilibrium_solves, &out->drawbar_N);
  return st;
}

}  // namespace wtim
