// Load-sinkage equilibrium: the sinkage h at which F_z(h) = W for a wheel at a
// given slip and slip angle.  Bracketing, then Brent's method, with a fixed
// bound on evaluations; every failure is a Status.
//
// Brent's method is written here rather than taken from a library because the
// evaluator must stay free of heap and exceptions (Boost's toms748 throws).
#pragma once

#include <cmath>

#include "wtim/evaluator.h"

namespace wtim {

struct EquilibriumSettings {
  int max_evaluations = 60;      ///< hard bound: bracketing plus Brent
  double load_tolerance = 1e-9;  ///< |F_z - W| <= load_tolerance * W
  double sinkage_tolerance_m = 1e-13;
  double initial_sinkage_m = 0.0;  ///< warm start; 0 picks radius / 16
  /// An ok equilibrium has |F_z - W| <= accept_tolerance * W.  Brent also
  /// stops when the sinkage is resolved to sinkage_tolerance_m, which a soil
  /// too stiff to resolve reaches with F_z far from W (a cohesion of 1e15 Pa
  /// was called ok); this is the bound on what that may leave.
  double accept_tolerance = 1e-6;
};

struct EquilibriumResult {
  WheelOutput<double> output;  ///< the wheel at the equilibrium sinkage
  int evaluations = 0;         ///< wrench evaluations used
};

/// Largest sinkage tried: just short of the radius (theta_f -> 90 deg).
constexpr double kMaxSinkageFraction = 1.0 - 1e-9;

/// The fixed-grid single-wheel evaluator, the default of solve_equilibrium.
struct FixedGridAtSinkage {
  Status operator()(const Params<double>& p, const ModelOptions& opt, double sinkage_m, double slip,
                    double slip_angle_rad, WheelOutput<double>* out) const {
    return evaluate_at_sinkage(p, opt, sinkage_m, slip, slip_angle_rad, out);
  }
};

namespace detail {
template <typename Evaluator>
struct LoadResidual {
  const Evaluator& evaluate;
  const Params<double>& p;
  const ModelOptions& opt;
  double load_N, slip, slip_angle_rad;
  int* evaluations;
  WheelOutput<double> last;

  Status operator()(double h, double* f) {
    ++*evaluations;
    const Status st = evaluate(p, opt, h, slip, slip_angle_rad, &last);
    *f = last.wrench.force_N.z() - load_N;
    return st;
  }
};

/// Brent's method on [a, b] with f(a) f(b) <= 0.  Returns the root estimate.
template <typename Residual>
Status brent(Residual& f, double a, double fa, double b, double fb, const EquilibriumSettings& cfg, double* root) {
  double c = a, fc = fa, d = b - a, e = d;
  const double ftol = cfg.load_tolerance * f.load_N;
  while (*f.evaluations < cfg.max_evaluations) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2 * 1e-16 * std::abs(b) + 0.5 * cfg.sinkage_tolerance_m;
    const double m = 0.5 * (c - b);
    if (std::abs(fb) <= ftol || std::abs(m) <= tol) {
      *root = b;
      return Status::Ok();
    }
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {  // interpolate
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2 * m * s;
        q = 1 - s;
      } else {
        const double qa = fa / fc, r = fb / fc;
        p = s * (2 * m * qa * (qa - r) - (b - a) * (r - 1));
        q = (qa - 1) * (r - 1) * (s - 1);
      }
      if (p > 0)
        q = -q;
      else
        p = -p;
      if (2 * p < std::min(3 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0 ? tol : -tol);
    const Status st = f(b, &fb);
    if (!st.ok()) return st;
  }
  return make_status(StatusCode::kNotConverged, "load_N", f.load_N, "equilibrium hit its evaluation bound");
}
}  // namespace detail

/// Solves F_z(h) = load_N for the single-wheel case, with `evaluate` (by
/// default the fixed-grid evaluator; the adaptive reference for comparisons).
template <typename Evaluator = FixedGridAtSinkage>
Status solve_equilibrium(const Params<double>& p, const ModelOptions& opt, double load_N, double slip,
                         double slip_angle_rad, const EquilibriumSettings& cfg, EquilibriumResult* result,
                         const Evaluator& evaluate = Evaluator{}) {
  *result = EquilibriumResult{};
  if (!(std::isfinite(load_N) && load_N > 0.0)) {
    return make_status(StatusCode::kInvalidInput, "load_N", load_N, "must be finite and > 0");
  }
  const Status valid = validate_params(p, opt);
  if (!valid.ok()) return valid;
  detail::LoadResidual<Evaluator> f{evaluate, p, opt, load_N, slip, slip_angle_rad, &result->evaluations, {}};

  // Bracket: F_z(0) = -W < 0; grow h until F_z(h) >= W or h reaches the radius.
  const double h_max = kMaxSinkageFraction * p.radius_m();
  double lo = 0.0, f_lo = -load_N;
  double hi = cfg.initial_sinkage_m > 0.0 ? std::min(cfg.initial_sinkage_m, h_max) : p.radius_m() / 16.0;
  double f_hi = 0.0;
  for (;;) {
    const Status st = f(hi, &f_hi);
    if (!st.ok()) return st;
    if (f_hi >= 0.0) break;
    lo = hi;
    f_lo = f_hi;
    if (hi >= h_max) {
      return make_status(StatusCode::kCannotCarryLoad, "load_N", load_N,
                         "exceeds the largest F_z the soil carries below sinkage = radius");
    }
    hi = std::min(2.0 * hi, h_max);
    if (result->evaluations >= cfg.max_evaluations) {
      return make_status(StatusCode::kNotConverged, "load_N", load_N, "bracketing hit its evaluation bound");
    }
  }
  double h = hi;
  const Status st = detail::brent(f, lo, f_lo, hi, f_hi, cfg, &h);
  if (!st.ok()) return st;
  const int used = result->evaluations;
  const Status final_st = evaluate(p, opt, h, slip, slip_angle_rad, &result->output);
  result->evaluations = used + 1;
  if (final_st.ok() && !(std::abs(result->output.wrench.force_N.z() - load_N) <= cfg.accept_tolerance * load_N)) {
    return make_status(StatusCode::kNotConverged, "load_N", load_N,
                       "F_z cannot be brought to the load at any resolvable sinkage (a soil too stiff to resolve)");
  }
  return final_st;
}

}  // namespace wtim
