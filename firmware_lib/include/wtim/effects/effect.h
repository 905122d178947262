// Physical effects beyond the paper, as modules.
//
// An effect is a struct that derives from EffectBase and declares:
//   kName        its name, also its config table [effects.<name>]
//   kActsOn      where it acts (see ActsOn)
//   kDescription one line of physics, with kSource, its literature source
//   kParams      its parameters, rows of the parameter table (param_spec.h):
//                path, unit, config-to-SI factor, default, bounds, plausible
//                range, prior width, accuracy target
// and overrides the hooks it needs.  Hooks are static templates on the scalar,
// so that the evaluator (double) and the fit (ceres::Jet) run the same lines.
// Each hook receives `q`, the effect's own slice of the parameter vector.
//
// To add an effect: write one header like slip_sinkage.h, and add it to the
// list in registry.h.  Nothing else changes (docs/model_lab.md walks through it).
#pragma once

#include <array>

#include "wtim/contact_state.h"
#include "wtim/param_spec.h"

namespace wtim {

enum class ActsOn { kContactGeometry, kNormalStress, kShearStress, kWrench, kMeasurement };

constexpr const char* acts_on_name(ActsOn a) {
  switch (a) {
    case ActsOn::kContactGeometry:
      return "contact_geometry";
    case ActsOn::kNormalStress:
      return "normal_stress";
    case ActsOn::kShearStress:
      return "shear_stress";
    case ActsOn::kWrench:
      return "wrench";
    case ActsOn::kMeasurement:
      return "measurement";
  }
  return "unknown";
}

/// One parameter of an effect: a row of the parameter table (param_spec.h),
/// e.g. path "effects.slip_sinkage.n1".  SI values; a key in other units
/// ("_deg") states its config_to_si factor and the config reader converts.
using EffectParam = ParamSpec;

/// What the wrench hooks may use: the contact at the wheel centre and soil.
template <typename T>
struct WrenchContext {
  T sinkage_m;  ///< h_f at y = 0
  T radius_m, width_m;
  T cohesion_Pa, friction_angle_rad, unit_weight_N_m3;
  T slip;
  Vec3<T> velocity_m_s;  ///< v of the wheel centre in Sigma_2 (its direction gives the slip angle)
  T theta_r_rad;         ///< exit angle of the centre section
};

/// The channels a sensor sees, by wtim's measurement CSV names.
template <typename T>
struct ChannelPrediction {
  T drawbar_N, lateral_N, torque_Nm, sinkage_m;
};

/// What the measurement hooks may use besides the soil wrench.
template <typename T>
struct MeasurementContext {
  T wheel_speed_rad_s;  ///< omega of the wheel relative to its carrier
};

/// What the contact-geometry hooks may use.
template <typename T>
struct GeometryContext {
  T radius_m, width_m;
  T slip;
};

/// The surface the wheel presses into, relative to the reference surface that
/// a sinkage sensor measures from.  The model's own geometry (eq 10-12) works
/// on the contact surface: contact sinkage = measured sinkage - depth_m.
template <typename T>
struct ContactSurface {
  T depth_m;  ///< how far the contact surface lies below the reference surface (a rut) [m]
};

/// What the stress hooks may use at one point P(y, theta) of the rim.  The
/// hooks act on the cylinder (eq 16-27); the side walls (eq 37-42) keep their
/// passive pressure.
template <typename T>
struct StressContext {
  T theta_rad;                 ///< the point, Fig 6
  T theta_f_rad, theta_r_rad;  ///< entry and exit of the section
  T sinkage_m;                 ///< h_f of the section, on the contact surface
  T radius_m;                  ///< of the circle the point lies on
  T slip;
  T cohesion_Pa, friction_angle_rad;
};

/// No-op hooks: an effect overrides the ones at its point of action
/// (kActsOn).  A hook adds to or replaces the value it is handed; the
/// appliers in apply.h call the enabled effects in registry order.
struct EffectBase {
  // ActsOn::kContactGeometry: before eq 10-12 are evaluated.
  template <typename T>
  static void adjust_contact_surface(const T* /*q*/, const GeometryContext<T>& /*ctx*/, ContactSurface<T>* /*s*/) {}
  // ActsOn::kNormalStress: the exponent of eq 16 once per evaluation, and
  // the stress at each point after eq 16/33.
  template <typename T>
  static void adjust_sinkage_exponent(const T* /*q*/, const T& /*slip*/, T* /*n*/) {}
  template <typename T>
  static void adjust_normal_stress(const T* /*q*/, const StressContext<T>& /*at*/, T* /*normal_Pa*/) {}
  // ActsOn::kShearStress: the shear stress at each point after eq 21-27.
  template <typename T>
  static void adjust_shear_stress(const T* /*q*/, const StressContext<T>& /*at*/, const T& /*normal_Pa*/,
                                  T* /*tangential_Pa*/, T* /*lateral_Pa*/) {}
  // ActsOn::kWrench: terms added to the integrated soil wrench.
  template <typename T>
  static void add_wrench(const T* /*q*/, const WrenchContext<T>& /*ctx*/, Wrench<T>* /*w*/) {}
  // ActsOn::kMeasurement: what a sensor reads of the wrench.
  template <typename T>
  static void adjust_measurement(const T* /*q*/, const MeasurementContext<T>& /*ctx*/, ChannelPrediction<T>* /*m*/) {}
};

}  // namespace wtim
