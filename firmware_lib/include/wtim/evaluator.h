// The public entry point of the model: the soil wrench on one wheel.
//
//   wtim::Params<double> p = ...;          // const model parameters
//   wtim::ModelOptions opt;                // discrete choices and grid
//   wtim::WheelOutput<double> out;         // written by the evaluator
//   wtim::Status st = wtim::evaluate(p, opt, state, &out);
//
// Templated on the scalar: double on the robot, ceres::Jet in the fit.  No
// heap, no exceptions; errors are Status values, and no NaN leaves.
#pragma once

#include <cmath>

#include "wtim/contact_geometry.h"
#include "wtim/kinematics.h"
#include "wtim/validate.h"
#include "wtim/wrench_integrator.h"

namespace wtim {

template <typename T>
struct WheelOutput {
  Wrench<T> wrench;      ///< soil on wheel, Sigma_2, about the wheel centre
  T slip = T(0);         ///< eq 20
  T sinkage_m = T(0);    ///< h_f at y = 0 below the reference surface (what a sinkage sensor reads)
  T theta_f_rad = T(0);  ///< at y = 0
  T theta_r_rad = T(0);  ///< at y = 0
  T theta_m_rad = T(0);  ///< at y = 0

  /// The driving torque the motor supplies, -M_y [N m].
  T torque_Nm() const { return -wrench.moment_Nm.y(); }
};

namespace detail {
template <typename T>
Wrench<T> integrate_on_grid(const EvaluationContext<T>& ctx, const GridSize& g) {
  if (g.theta_nodes == 4 && g.y_nodes == 2) return integrate_wrench<4, 2>(ctx);
  if (g.theta_nodes == 12 && g.y_nodes == 6) return integrate_wrench<12, 6>(ctx);
  if (g.theta_nodes == 16 && g.y_nodes == 8) return integrate_wrench<16, 8>(ctx);
  if (g.theta_nodes == 32 && g.y_nodes == 16) return integrate_wrench<32, 16>(ctx);
  return integrate_wrench<8, 4>(ctx);  // kDefaultGrid; validate_params rejects any other size
}

template <typename T>
bool all_finite(const WheelOutput<T>& o) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(value_of(o.wrench.force_N[i])) || !std::isfinite(value_of(o.wrench.moment_Nm[i]))) {
      return false;
    }
  }
  return std::isfinite(value_of(o.slip)) && std::isfinite(value_of(o.theta_f_rad)) &&
         std::isfinite(value_of(o.theta_r_rad)) && std::isfinite(value_of(o.theta_m_rad));
}

template <typename T>
WrenchContext<T> wrench_context(const Params<T>& p, const T& sinkage_m, const T& slip, const Vec3<T>& velocity_m_s,
                                const T& theta_r_rad) {
  return WrenchContext<T>{
      sinkage_m, p.radius_m(), p.width_m(), p.cohesion_Pa(), p.friction_angle_rad(), p.unit_weight_N_m3(),
      slip,      velocity_m_s, theta_r_rad};
}

/// The deepest section sinkage; h_f(y) is linear in y, so it is at an edge.
template <typename T>
T deepest_sinkage(const Params<T>& p, const ContactState<T>& s) {
  const T half_b = p.width_m() / T(2);
  const GroundLine<T> ground = ground_line(p.radius_m(), s);
  const T left = ground.sinkage_at(half_b);
  const T right = ground.sinkage_at(T(-half_b));
  return left > right ? left : right;
}
}  // namespace detail

/// Slack on the slip range [-1, 1] for rounding in eq 20.
constexpr double kSlipRoundingSlack = 1e-12;

/// The soil wrench for a wheel in contact state `s` (Sigma_2).
template <typename T>
Status evaluate(const Params<T>& p, const ModelOptions& opt, const ContactState<T>& s, WheelOutput<T>* out) {
  *out = WheelOutput<T>{};
  Status st = validate_params(p, opt);
  if (!st.ok()) return st;
  st = validate_state(s);
  if (!st.ok()) return st;
  const T r = p.radius_m();
  const T slip = slip_ratio(s, r, opt.slip_definition);
  if (!(std::abs(value_of(slip)) <= 1.0 + kSlipRoundingSlack)) {
    return make_status(StatusCode::kInvalidInput, "slip", value_of(slip),
                       "must be in [-1, 1] (the wheel spins backward)");
  }
  const T deepest = detail::deepest_sinkage(p, s);
  if (!(deepest < r)) {
    return make_status(StatusCode::kSinkageBeyondRadius, "sinkage_m", value_of(deepest),
                       "reaches the wheel radius: theta_f would exceed 90 deg, outside the model");
  }
  using std::abs;
  const Vec3<T>& v = s.velocity_m_s;
  const T speed_scale = abs(v.x()) + abs(v.y()) + abs(v.z()) + abs(s.angular_velocity_rad_s.y() * r);
  const GroundLine<T> ground = contact_ground_line(p, opt, s, slip);
  const EvaluationContext<T> ctx{&p,
                                 &opt,
                                 &s,
                                 make_stress_law(p, opt, speed_scale, slip),
                                 slip,
                                 ground,
                                 section_geometry(p, opt, ground, s.centre_distance_m, zero_like(r), slip)};

  out->wrench = detail::integrate_on_grid(ctx, opt.grid);
  add_effect_wrenches(
      p, opt, detail::wrench_context(p, ctx.ground.centre_sinkage_m, slip, s.velocity_m_s, ctx.centre.theta_r_rad),
      &out->wrench);
  out->slip = slip;
  const SectionGeometry<T>& centre = ctx.centre;
  out->sinkage_m = centre.sinkage_m + ground.surface_depth_m;
  out->theta_f_rad = centre.theta_f_rad;
  out->theta_r_rad = centre.theta_r_rad;
  out->theta_m_rad = centre.theta_m_rad;
  if (!detail::all_finite(*out)) {
    *out = WheelOutput<T>{};
    return make_status(StatusCode::kNumericalFailure, "wrench", 0.0, "a non-finite value was caught");
  }
  return Status::Ok();
}

/// The single-wheel test-bed case at a given sinkage, slip and slip angle
/// (see single_wheel_state for the kinematics).
template <typename T>
Status evaluate_at_sinkage(const Params<T>& p, const ModelOptions& opt, const T& sinkage_m, const T& slip,
                           const T& slip_angle_rad, WheelOutput<T>* out) {
  *out = WheelOutput<T>{};
  const double h = value_of(sinkage_m), s = value_of(slip), beta = value_of(slip_angle_rad);
  if (!(std::isfinite(h) && h >= 0.0)) {
    return make_status(StatusCode::kInvalidInput, "sinkage_m", h, "must be finite and >= 0");
  }
  if (!(std::isfinite(s) && s >= -1.0 && s <= 1.0)) {
    return make_status(StatusCode::kInvalidInput, "slip", s, "must be in [-1, 1]");
  }
  const double beta_limit = opt.slip_definition == SlipDefinition::kTotalSpeed ? 90.0 : 90.0 - 1e-9;
  if (!(std::isfinite(beta) && std::abs(beta) <= beta_limit * kDegToRad)) {
    return make_status(StatusCode::kInvalidInput, "slip_angle_deg", beta / kDegToRad,
                       opt.slip_definition == SlipDefinition::kTotalSpeed
                           ? "must be in [-90, 90]"
                           : "must be in (-90, 90) for longitudinal slip (v_x = 0 at 90 deg)");
  }
  if (!(value_of(p.radius_m()) > 0.0)) return validate_params(p, opt);
  if (!(h < value_of(p.radius_m()))) {
    return make_status(StatusCode::kSinkageBeyondRadius, "sinkage_m", h,
                       "reaches the wheel radius: theta_f would exceed 90 deg, outside the model");
  }
  return evaluate(p, opt, single_wheel_state(p.radius_m(), sinkage_m, slip, slip_angle_rad, opt.slip_definition), out);
}

}  // namespace wtim
