// Physical effects beyond the paper, as modules.
//
// An effect is a struct that derives from EffectBase and declares:
//   kName        its name, also its config table [effects.<name>]
//   kActsOn      where it acts (see ActsOn)
//   kDescription one line of physics, with kSource, its literature source
//   kParams      its parameters: dotted config path, default, bounds, prior
// and overrides the hooks it needs.  Hooks are static templates on the scalar,
// so that the evaluator (double) and the fit (ceres::Jet) run the same lines.
// Each hook receives `q`, the effect's own slice of the parameter vector.
//
// To add an effect: write one header like slip_sinkage.h, and add it to the
// list in registry.h.  Nothing else changes (docs/model_lab.md walks through it).
#pragma once

#include <array>

#include "wtim/contact_state.h"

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

/// One parameter of an effect, in SI units (its config key carries the unit).
struct EffectParam {
  const char* path;      ///< e.g. "effects.slip_sinkage.n1"
  double default_value;  ///< the value when the config does not give one
  double lower, upper;   ///< physical bounds, enforced by validation and the fit
  double prior_sigma;    ///< weak prior width around the default, for the fit
};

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

/// No-op hooks: an effect overrides the ones at its point of action.
struct EffectBase {
  template <typename T>
  static void adjust_sinkage_exponent(const T* /*q*/, const T& /*slip*/, T* /*n*/) {}
  template <typename T>
  static void add_wrench(const T* /*q*/, const WrenchContext<T>& /*ctx*/, Wrench<T>* /*w*/) {}
  template <typename T>
  static void adjust_measurement(const T* /*q*/, const MeasurementContext<T>& /*ctx*/, ChannelPrediction<T>* /*m*/) {}
};

}  // namespace wtim
