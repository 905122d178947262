// Domain checks of every model input.  Each failure names the field (by its
// config path) and its value in the config's units.
#pragma once

#include <cmath>

#include "wtim/contact_state.h"
#include "wtim/params.h"
#include "wtim/scalar_math.h"
#include "wtim/status.h"

namespace wtim {

namespace detail {
template <typename T>
Status param_error(const Params<T>& p, Param id, const char* reason) {
  const ParamInfo& info = param_info(id);
  return make_status(StatusCode::kInvalidParameter, info.path, value_of(p[id]) / info.config_to_si, reason);
}
template <typename T>
bool positive(const Params<T>& p, Param id) {
  return value_of(p[id]) > 0.0;
}
}  // namespace detail

inline bool is_supported_grid(const GridSize& g) {
  for (const GridSize& s : kSupportedGrids) {
    if (s.theta_nodes == g.theta_nodes && s.y_nodes == g.y_nodes) return true;
  }
  return false;
}

template <typename T>
Status validate_params(const Params<T>& p, const ModelOptions& opt) {
  using detail::param_error;
  using detail::positive;
  for (const ParamInfo& info : kParamInfo) {
    if (!std::isfinite(value_of(p[info.id]))) return param_error(p, info.id, "must be finite");
  }
  if (!positive(p, Param::kRadius)) return param_error(p, Param::kRadius, "must be > 0");
  if (!positive(p, Param::kWidth)) return param_error(p, Param::kWidth, "must be > 0");
  const double r = value_of(p.radius_m());
  const double h_g = value_of(p.grouser_height_m());
  if (!(h_g >= 0.0 && h_g < r)) return param_error(p, Param::kGrouserHeight, "must be in [0, wheel.radius)");
  const double mu = value_of(p.grouser_area_ratio());
  if (!(mu >= 0.0 && mu <= 1.0)) return param_error(p, Param::kGrouserAreaRatio, "must be in [0, 1]");
  const double phi = value_of(p.friction_angle_rad());
  if (!(phi > 0.0 && phi < kPi / 2)) return param_error(p, Param::kFrictionAngle, "must be in (0, 90) deg");
  if (!positive(p, Param::kSinkageExponent)) return param_error(p, Param::kSinkageExponent, "must be > 0");
  if (value_of(p.cohesion_Pa()) < 0.0) return param_error(p, Param::kCohesion, "must be >= 0");
  if (value_of(p.unit_weight_N_m3()) < 0.0) return param_error(p, Param::kUnitWeight, "must be >= 0");
  if (opt.pressure == PressureLaw::kBekker) {
    if (!(value_of(p.k_c() / p.width_m() + p.k_phi()) > 0.0)) {
      return param_error(p, Param::kKphi, "must make k_c / b + k_phi > 0");
    }
  } else if (!(value_of(p.cohesion_Pa() * p.k_c_reece() + p.unit_weight_N_m3() * p.width_m() * p.k_phi_reece()) >
               0.0)) {
    return param_error(p, Param::kKphiReece, "must make c k'_c + gamma b k'_phi > 0");
  }
  const bool wong = opt.shear == ShearLaw::kWong;
  if (wong) {
    const double kr = value_of(p.residual_shear_ratio());
    if (!(kr > 0.0 && kr <= 1.0)) return param_error(p, Param::kResidualShearRatio, "must be in (0, 1]");
  }
  if (opt.shear_direction == ShearDirection::kAnisotropic) {
    const Param t = wong ? Param::kPeakShearDisplacementTangential : Param::kShearModulusTangential;
    const Param l = wong ? Param::kPeakShearDisplacementLateral : Param::kShearModulusLateral;
    if (!positive(p, t)) return param_error(p, t, "must be > 0 for anisotropic shear");
    if (!positive(p, l)) return param_error(p, l, "must be > 0 for anisotropic shear");
  }
  // The isotropic modulus also serves the side walls.
  if (opt.shear_direction == ShearDirection::kIsotropic || opt.sidewalls) {
    const Param k = wong ? Param::kPeakShearDisplacement : Param::kShearModulus;
    if (!positive(p, k)) return param_error(p, k, "must be > 0");
  }
  Status effect_status = Status::Ok();
  RegisteredEffects::for_each([&](auto effect, int index, int offset) {
    using E = decltype(effect);
    if (!opt.effect_enabled(index) || !effect_status.ok()) return;
    for (std::size_t k = 0; k < E::kParams.size(); ++k) {
      const EffectParam& spec = E::kParams[k];
      const double v = value_of(p.values[kNumCoreParams + offset + static_cast<int>(k)]);
      if (!spec.bounds.contains(v)) {
        effect_status =
            make_status(StatusCode::kInvalidParameter, spec.path, v / spec.config_to_si, "is outside its bounds");
        return;
      }
    }
  });
  if (!effect_status.ok()) return effect_status;
  if (!is_supported_grid(opt.grid)) {
    return make_status(StatusCode::kInvalidParameter, "model.grid", opt.grid.theta_nodes,
                       "is not one of the compiled grids [4,2] [8,4] [12,6] [16,8] [32,16]");
  }
  return Status::Ok();
}

template <typename T>
Status validate_state(const ContactState<T>& s) {
  const char* names[3] = {"velocity_m_s.x", "velocity_m_s.y", "velocity_m_s.z"};
  const char* wnames[3] = {"angular_velocity_rad_s.x", "angular_velocity_rad_s.y", "angular_velocity_rad_s.z"};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(value_of(s.velocity_m_s[i]))) {
      return make_status(StatusCode::kInvalidInput, names[i], value_of(s.velocity_m_s[i]), "must be finite");
    }
    if (!std::isfinite(value_of(s.angular_velocity_rad_s[i]))) {
      return make_status(StatusCode::kInvalidInput, wnames[i], value_of(s.angular_velocity_rad_s[i]), "must be finite");
    }
  }
  if (!std::isfinite(value_of(s.centre_distance_m))) {
    return make_status(StatusCode::kInvalidInput, "centre_distance_m", value_of(s.centre_distance_m), "must be finite");
  }
  const double alpha = value_of(s.tilt_rad);
  if (!(std::isfinite(alpha) && std::abs(alpha) < kPi / 2)) {
    return make_status(StatusCode::kInvalidInput, "tilt_rad", alpha, "must be finite and in (-90, 90) deg");
  }
  if (!std::isfinite(value_of(s.gravity_z2))) {
    return make_status(StatusCode::kInvalidInput, "gravity_z2", value_of(s.gravity_z2), "must be finite");
  }
  return Status::Ok();
}

}  // namespace wtim
