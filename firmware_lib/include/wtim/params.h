// Parameters of the wheel-terrain model.
//
// All continuous parameters live in one fixed-size vector indexed by `Param`,
// so that one table (kParamInfo) names every parameter by its dotted config
// path, and any of them can be cast to a Ceres Jet and freed in a fit.
// Discrete model choices (which pressure law, which shear law, ...) live in
// `ModelOptions`; they are never differentiated.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "wtim/constants.h"
#include "wtim/effects/registry.h"
#include "wtim/param_spec.h"

namespace wtim {


/// Index of each continuous parameter.  The order is an ABI of the estimator's
/// parameter vector and of lcm parameter ids: append, never reorder.
enum class Param : int {
  kCohesion = 0,                     ///< c [Pa]
  kFrictionAngle,                    ///< phi [rad]
  kSinkageExponent,                  ///< n [-]
  kKc,                               ///< k_c [N/m^(n+1)], Bekker
  kKphi,                             ///< k_phi [N/m^(n+2)], Bekker
  kKcReece,                          ///< k'_c [-], Reece
  kKphiReece,                        ///< k'_phi [-], Reece
  kUnitWeight,                       ///< gamma [N/m^3]
  kShearModulus,                     ///< K [m], Janosi
  kResidualShearRatio,               ///< K_r [-], Wong
  kPeakShearDisplacement,            ///< K_w [m], Wong
  kShearModulusTangential,           ///< K_t [m], anisotropic Janosi
  kShearModulusLateral,              ///< K_l [m], anisotropic Janosi
  kPeakShearDisplacementTangential,  ///< K_wt [m], anisotropic Wong
  kPeakShearDisplacementLateral,     ///< K_wl [m], anisotropic Wong
  kRadius,                           ///< r [m], grouser-tip (shear) radius
  kWidth,                            ///< b [m]
  kGrouserHeight,                    ///< h_g [m]
  kGrouserAreaRatio,                 ///< mu [-]
  kThetaMA0,                         ///< a0 [-], eq 19
  kThetaMA1,                         ///< a1 [-], eq 19
  kExitB0,                           ///< b0 [-], eq 32
  kExitB1,                           ///< b1 [-], eq 32
  kRutLambda0,                       ///< lambda0 [-], eq 31
  kRutLambda1,                       ///< lambda1 [-], eq 31
  kCount                             ///< the core parameters; the effects' parameters follow (registry.h)
};

constexpr int kNumCoreParams = static_cast<int>(Param::kCount);
constexpr int kNumParams = kNumCoreParams + RegisteredEffects::kNumParams;

/// A row of the parameter table (param_spec.h) with its index.
struct ParamInfo : ParamSpec {
  Param id;
};

namespace detail {
constexpr double kDeg = kDegToRad;
constexpr Range kShearLength{2.0e-4, 0.2};  // 0.2 mm .. 20 cm
constexpr Range kUnitCoefficient{-1.0, 1.0};
constexpr AccuracyTarget kShearLengthAccuracy{0.0, 0.15};
constexpr PriorWidth kShearLengthPrior{0.01, 1.0};
constexpr ParamInfo row(Param id, const char* path, const char* unit, double config_to_si, Range bounds,
                        Range plausible, PriorWidth prior, AccuracyTarget accuracy) {
  return ParamInfo{{path, unit, config_to_si, 0.0, bounds, plausible, prior, accuracy}, id};
}
/// A row whose plausible range is its bounds and whose prior is 1/1000 of them.
constexpr ParamInfo plain_row(Param id, const char* path, const char* unit, Range bounds) {
  return row(id, path, unit, 1.0, bounds, bounds, relative_prior_in(bounds), kNoAccuracyTarget);
}
}  // namespace detail

// The core parameters.  Bounds are what the model and the fit accept; the
// plausible ranges span the published soils (J. Y. Wong, Theory of Ground
// Vehicles, 4th ed., Table 2.3 and 2.6: snow .. heavy clay .. LETE sand) and
// the regolith simulants of the paper; the accuracy targets (2 sigma) are
// those of the estimator's accuracy table: phi 1.5 deg, K 15 %, c the larger
// of 0.3 kPa and 30 % (clay's c is never known to 0.3 kPa).
// clang-format off
inline constexpr std::array<ParamInfo, kNumCoreParams> kCoreParamInfo = {{
  detail::row(Param::kCohesion, "soil.cohesion", "Pa", 1.0,
              {0.0, 1.0e5}, {0.0, 7.0e4}, {2000.0, 1.0}, {300.0, 0.3}),
  detail::row(Param::kFrictionAngle, "soil.friction_angle_deg", "deg", detail::kDeg,
              {1.0 * detail::kDeg, 60.0 * detail::kDeg}, {5.0 * detail::kDeg, 50.0 * detail::kDeg},
              {10.0 * detail::kDeg, 0.0}, {1.5 * detail::kDeg, 0.0}),
  detail::row(Param::kSinkageExponent, "soil.sinkage_exponent", "-", 1.0,
              {0.2, 2.0}, {0.2, 1.7}, relative_prior_in({0.2, 2.0}), kNoAccuracyTarget),
  detail::row(Param::kKc, "soil.k_c", "N/m^(n+1)", 1.0,  // Wong lists negative k_c
              {-1.0e6, 1.0e7}, {-1.0e5, 1.0e6}, relative_prior_in({-1.0e6, 1.0e7}), kNoAccuracyTarget),
  detail::row(Param::kKphi, "soil.k_phi", "N/m^(n+2)", 1.0,
              {1.0e3, 1.0e9}, {1.0e4, 1.0e8}, relative_prior_in({1.0e3, 1.0e9}), kNoAccuracyTarget),
  detail::plain_row(Param::kKcReece, "soil.k_c_reece", "-", {-1.0e3, 1.0e4}),
  detail::plain_row(Param::kKphiReece, "soil.k_phi_reece", "-", {-1.0e3, 1.0e5}),
  detail::row(Param::kUnitWeight, "soil.unit_weight", "N/m^3", 1.0,
              {0.0, 3.0e4}, {1.0e3, 2.5e4}, relative_prior_in({0.0, 3.0e4}), kNoAccuracyTarget),
  detail::row(Param::kShearModulus, "soil.shear_modulus", "m", 1.0,
              detail::kShearLength, {5.0e-4, 0.05}, detail::kShearLengthPrior, detail::kShearLengthAccuracy),
  detail::plain_row(Param::kResidualShearRatio, "soil.residual_shear_ratio", "-", {0.05, 1.0}),
  detail::row(Param::kPeakShearDisplacement, "soil.peak_shear_displacement", "m", 1.0,
              detail::kShearLength, {5.0e-4, 0.05}, detail::kShearLengthPrior, detail::kShearLengthAccuracy),
  detail::row(Param::kShearModulusTangential, "soil.shear_modulus_tangential", "m", 1.0,
              detail::kShearLength, {5.0e-4, 0.05}, detail::kShearLengthPrior, detail::kShearLengthAccuracy),
  detail::row(Param::kShearModulusLateral, "soil.shear_modulus_lateral", "m", 1.0,
              detail::kShearLength, {5.0e-4, 0.05}, detail::kShearLengthPrior, detail::kShearLengthAccuracy),
  detail::row(Param::kPeakShearDisplacementTangential, "soil.peak_shear_displacement_tangential", "m", 1.0,
              detail::kShearLength, {5.0e-4, 0.05}, detail::kShearLengthPrior, detail::kShearLengthAccuracy),
  detail::row(Param::kPeakShearDisplacementLateral, "soil.peak_shear_displacement_lateral", "m", 1.0,
              detail::kShearLength, {5.0e-4, 0.05}, detail::kShearLengthPrior, detail::kShearLengthAccuracy),
  detail::plain_row(Param::kRadius, "wheel.radius", "m", {0.01, 2.0}),
  detail::plain_row(Param::kWidth, "wheel.width", "m", {0.01, 2.0}),
  detail::plain_row(Param::kGrouserHeight, "wheel.grouser_height", "m", {0.0, 0.1}),
  detail::plain_row(Param::kGrouserAreaRatio, "wheel.grouser_area_ratio", "-", {0.0, 1.0}),
  detail::plain_row(Param::kThetaMA0, "model.theta_m.0", "-", detail::kUnitCoefficient),
  detail::plain_row(Param::kThetaMA1, "model.theta_m.1", "-", detail::kUnitCoefficient),
  detail::plain_row(Param::kExitB0, "model.theta_r.0", "-", detail::kUnitCoefficient),
  detail::plain_row(Param::kExitB1, "model.theta_r.1", "-", detail::kUnitCoefficient),
  detail::plain_row(Param::kRutLambda0, "model.rut_ratio.0", "-", {-2.0, 2.0}),
  detail::plain_row(Param::kRutLambda1, "model.rut_ratio.1", "-", {-2.0, 2.0}),
}};
// clang-format on

namespace detail {
constexpr std::array<ParamInfo, kNumParams> make_param_info() {
  std::array<ParamInfo, kNumParams> all{};
  for (int i = 0; i < kNumCoreParams; ++i) all[i] = kCoreParamInfo[i];
  RegisteredEffects::for_each([&all](auto effect, int /*index*/, int offset) {
    using E = decltype(effect);
    for (std::size_t k = 0; k < E::kParams.size(); ++k) {
      const int id = kNumCoreParams + offset + static_cast<int>(k);
      all[id] = ParamInfo{E::kParams[k], static_cast<Param>(id)};
    }
  });
  return all;
}
}  // namespace detail

/// Every parameter: the core ones, then each registered effect's, in order.
inline constexpr std::array<ParamInfo, kNumParams> kParamInfo = detail::make_param_info();

constexpr const ParamInfo& param_info(Param p) { return kParamInfo[static_cast<int>(p)]; }

/// Index of effect E in RegisteredEffects, and of its first parameter.
template <typename E>
constexpr int effect_index() {
  int found = -1;
  RegisteredEffects::for_each([&found](auto effect, int index, int /*offset*/) {
    if (std::is_same_v<decltype(effect), E>) found = index;
  });
  return found;
}
template <typename E>
constexpr Param effect_param(int k) {
  int first = -1;
  RegisteredEffects::for_each([&first](auto effect, int /*index*/, int offset) {
    if (std::is_same_v<decltype(effect), E>) first = offset;
  });
  return static_cast<Param>(kNumCoreParams + first + k);
}

/// Looks a parameter up by its dotted config path.  Returns false if unknown.
inline bool find_param(const char* path, Param* out) {
  for (const ParamInfo& info : kParamInfo) {
    if (std::strcmp(info.path, path) == 0) {
      *out = info.id;
      return true;
    }
  }
  return false;
}

enum class PressureLaw { kBekker, kReece };                ///< eq 17
enum class ShearLaw { kJanosi, kWong };                    ///< eq 22 / eq 24
enum class ShearDirection { kIsotropic, kAnisotropic };    ///< eq 25 / eq 26-27
enum class ExitAngleLaw { kLinearInSlip, kRutRatio };      ///< eq 32 / eq 12 + 31
enum class SlipDefinition { kLongitudinal, kTotalSpeed };  ///< eq 20 with v_x / with |v|

/// Gauss-Legendre nodes per theta segment and per y segment.  Only the sizes
/// in kSupportedGrids are compiled; see detail::integrate_on_grid (evaluator.h).
struct GridSize {
  int theta_nodes = 8;
  int y_nodes = 4;
};

inline constexpr std::array<GridSize, 5> kSupportedGrids = {{{4, 2}, {8, 4}, {12, 6}, {16, 8}, {32, 16}}};
inline constexpr GridSize kDefaultGrid = {8, 4};

struct ModelOptions {
  PressureLaw pressure = PressureLaw::kBekker;
  ShearLaw shear = ShearLaw::kJanosi;
  ShearDirection shear_direction = ShearDirection::kIsotropic;
  ExitAngleLaw exit_angle = ExitAngleLaw::kLinearInSlip;
  SlipDefinition slip_definition = SlipDefinition::kLongitudinal;
  bool sidewalls = false;  ///< eq 37-42
  GridSize grid = kDefaultGrid;
  std::uint32_t effects = 0;  ///< bit i: RegisteredEffects' effect i is on

  bool effect_enabled(int index) const { return ((effects >> index) & 1u) != 0u; }
  template <typename E>
  bool enabled() const {
    return effect_enabled(effect_index<E>());
  }
  template <typename E>
  void enable(bool on = true) {
    const std::uint32_t bit = 1u << effect_index<E>();
    effects = on ? (effects | bit) : (effects & ~bit);
  }
};

/// The continuous parameters, templated on the scalar so that the same model
/// runs on double and on ceres::Jet.  Accessors carry the units.
template <typename T>
struct Params {
  Eigen::Matrix<T, kNumParams, 1> values = Eigen::Matrix<T, kNumParams, 1>::Zero();

  T& operator[](Param p) { return values[static_cast<int>(p)]; }
  const T& operator[](Param p) const { return values[static_cast<int>(p)]; }

  template <typename U>
  Params<U> cast() const {
    Params<U> out;
    for (int i = 0; i < kNumParams; ++i) out.values[i] = U(values[i]);
    return out;
  }

  const T& cohesion_Pa() const { return (*this)[Param::kCohesion]; }
  const T& friction_angle_rad() const { return (*this)[Param::kFrictionAngle]; }
  const T& sinkage_exponent() const { return (*this)[Param::kSinkageExponent]; }
  const T& k_c() const { return (*this)[Param::kKc]; }
  const T& k_phi() const { return (*this)[Param::kKphi]; }
  const T& k_c_reece() const { return (*this)[Param::kKcReece]; }
  const T& k_phi_reece() const { return (*this)[Param::kKphiReece]; }
  const T& unit_weight_N_m3() const { return (*this)[Param::kUnitWeight]; }
  const T& shear_modulus_m() const { return (*this)[Param::kShearModulus]; }
  const T& residual_shear_ratio() const { return (*this)[Param::kResidualShearRatio]; }
  const T& peak_shear_displacement_m() const { return (*this)[Param::kPeakShearDisplacement]; }
  const T& radius_m() const { return (*this)[Param::kRadius]; }
  const T& width_m() const { return (*this)[Param::kWidth]; }
  const T& grouser_height_m() const { return (*this)[Param::kGrouserHeight]; }
  const T& grouser_area_ratio() const { return (*this)[Param::kGrouserAreaRatio]; }
  bool has_grousers() const { return (*this)[Param::kGrouserHeight] > 0.0; }
};

}  // namespace wtim
