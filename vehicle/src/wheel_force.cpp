#include "wtim/vehicle/wheel_force.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wtim/equilibrium.h"

namespace wtim::vehicle {

const char* wheel_event_name(WheelEvent e) {
  switch (e) {
    case WheelEvent::kAirborne: return "airborne";
    case WheelEvent::kCounterSpinSpin: return "counter_spin_spin";
    case WheelEvent::kCounterSpinSlide: return "counter_spin_slide";
    case WheelEvent::kSinkageClamped: return "sinkage_clamped";
    case WheelEvent::kStandstillBlend: return "standstill_blend";
    case WheelEvent::kDamperLimited: return "damper_limited";
    case WheelEvent::kEvaluatorFailed: return "evaluator_failed";
    case WheelEvent::kCount: break;
  }
  return "unknown";
}

SoilClass make_soil_class(std::string name, const Params<double>& params, const ModelOptions& options,
                          double static_load_N, double damping_ratio, double gravity_m_s2) {
  SoilClass s;
  s.name = std::move(name);
  s.params = params;
  s.options = options;
  s.static_load_N = static_load_N;
  EquilibriumResult eq;
  const Status st = solve_equilibrium(params, options, static_load_N, 0.0, 0.0, EquilibriumSettings{}, &eq);
  if (!st.ok()) {
    throw std::runtime_error("soil '" + s.name + "': no static sinkage for the wheel load " +
                             std::to_string(static_load_N) + " N: " + status_name(st.code) + " (" + st.field +
                             " " + st.reason + ")");
  }
  s.static_sinkage_m = eq.output.sinkage_m;
  // Central difference of F_z(h) at slip 0: the tangent stiffness of the
  // loading curve (eq 16-17 integrated), which sets the wheel-hop frequency.
  const double dh = 1e-3 * s.static_sinkage_m;
  WheelOutput<double> hi, lo;
  const Status a = evaluate_at_sinkage(params, options, s.static_sinkage_m + dh, 0.0, 0.0, &hi);
  const Status b = evaluate_at_sinkage(params, options, s.static_sinkage_m - dh, 0.0, 0.0, &lo);
  if (!a.ok() || !b.ok()) throw std::runtime_error("soil '" + s.name + "': stiffness evaluation failed");
  s.normal_stiffness_N_m = (hi.wrench.force_N.z() - lo.wrench.force_N.z()) / (2 * dh);
  const double mass_kg = static_load_N / gravity_m_s2;
  s.normal_damping_N_s_m = 2.0 * damping_ratio * std::sqrt(std::max(s.normal_stiffness_N_m, 0.0) * mass_kg);
  return s;
}

namespace {

void set_event(WheelResult* out, WheelEvent e) { out->events |= 1u << static_cast<int>(e); }

}  // namespace

void wheel_wrench(const Road& road, const WheelForceSettings& settings, const WheelKinematics& k,
                  WheelResult* out) {
  *out = WheelResult{};
  out->contact = ground_contact(*road.terrain, k.p_centre_0_m);
  const int cls = std::min<int>(road.soil_map->class_at(out->contact.point_0_m.x(), out->contact.point_0_m.y()),
                                road.num_soils - 1);
  out->soil_class = static_cast<std::uint8_t>(cls);
  const SoilClass& soil = road.soils[cls];
  const double r = soil.params.radius_m();
  const double half_b = 0.5 * soil.params.width_m();

  CarrierState<double> carrier;
  carrier.R_01 = k.R_01;
  carrier.v_0_m_s = k.v_centre_0_m_s;
  carrier.Omega_0_rad_s = k.Omega_carrier_0_rad_s;
  carrier.spin_rad_s = k.spin_rad_s;
  carrier.N_0 = out->contact.normal_0;
  carrier.centre_distance_m = out->contact.centre_distance_m;
  FrameChain<double> chain;
  ContactState<double> s = to_contact_frame(carrier, &chain);

  // Geometry (eq 10, firmware_lib's ground line): the deepest section is at an
  // edge of the width.
  const double cos_a = std::cos(s.tilt_rad);
  const double edge = half_b * std::abs(std::tan(s.tilt_rad));
  const GroundLine<double> ground = ground_line(r, s);
  const double deepest_m = std::max(ground.sinkage_at(half_b), ground.sinkage_at(-half_b));
  if (!(deepest_m > 0.0)) {
    set_event(out, WheelEvent::kAirborne);
    out->state = s;
    return;
  }
  if (deepest_m > settings.max_sinkage_fraction * r) {
    s.centre_distance_m = cos_a * (r + edge - settings.max_sinkage_fraction * r);
    set_event(out, WheelEvent::kSinkageClamped);
  }

  // Counter-spin (eq 20 outside [-1, 1]): after eq 6, v_x >= 0, so the wheel
  // spins against its travel when omega_y < 0.  Take the nearer edge of the
  // model's domain, continuous with the valid side of each edge:
  //  - spin dominates: evaluate in the spin's own frame with v_x = 0 (slip 1);
  //  - travel dominates: keep the travel frame with omega_y = 0 (slip -1).
  const double rim_m_s = s.angular_velocity_rad_s.y() * r;
  if (rim_m_s < 0.0 && s.velocity_m_s.x() > 0.0) {
    if (-rim_m_s >= s.velocity_m_s.x()) {
      turn_contact_frame(&s, &chain);  // eq 6, firmware_lib frames.h
      s.velocity_m_s.x() = 0.0;
      set_event(out, WheelEvent::kCounterSpinSpin);
    } else {
      s.angular_velocity_rad_s.y() = 0.0;
      set_event(out, WheelEvent::kCounterSpinSlide);
    }
  }
  out->state = s;

  out->status = evaluate(soil.params, soil.options, s, &out->model);
  Wrench<double> w2 = out->model.wrench;
  if (!out->status.ok()) {
    set_event(out, WheelEvent::kEvaluatorFailed);
    w2 = Wrench<double>{};
  }

  // Standstill: blend the motion-induced in-plane wrench to zero at rest.
  const double speed_m_s = std::max({std::abs(s.velocity_m_s.x()), std::abs(s.velocity_m_s.y()),
                                     std::abs(s.angular_velocity_rad_s.y() * r)});
  if (speed_m_s < settings.standstill_speed_m_s) {
    const double u = speed_m_s / settings.standstill_speed_m_s;
    const double blend = u * (2.0 - u);
    w2.force_N.x() *= blend;
    w2.force_N.y() *= blend;
    w2.moment_Nm.y() *= blend;
    w2.moment_Nm.z() *= blend;
    set_event(out, WheelEvent::kStandstillBlend);
  }

  const Wrench<double> w0 = wrench_in_world_frame(w2, chain);
  out->force_0_N = w0.force_N;
  out->moment_0_Nm = w0.moment_Nm;

  // Normal damper c_eff v_n, with c_eff growing with the contact (zero at
  // first touch) up to c at the static sinkage; it may only reduce the soil's
  // normal push to zero, never pull the wheel into the soil.
  const Eigen::Vector3d& N = out->contact.normal_0;
  const double v_n = k.v_centre_0_m_s.dot(N);
  const double centre_sinkage_m = std::max(ground_line(r, s).centre_sinkage_m, 0.0);
  const double share = std::clamp(centre_sinkage_m / soil.static_sinkage_m, 0.0, 1.0);
  double damper = -soil.normal_damping_N_s_m * share * v_n;
  const double soil_normal = out->force_0_N.dot(N);
  if (soil_normal + damper < 0.0) {
    damper = -std::max(soil_normal, 0.0);
    set_event(out, WheelEvent::kDamperLimited);
  }
  out->damper_N = damper;
  out->force_0_N += damper * N;
}

}  // namespace wtim::vehicle
