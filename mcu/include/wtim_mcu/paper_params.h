// Soil and wheel parameters of the paper's validation cases (Tables II, III,
// IV and VI), in SI units.  One builder per table so that the firmware and the
// host build the very same doubles.
#pragma once

#include "wtim/params.h"

namespace wtim_mcu {

using wtim::Param;
using wtim::Params;

using wtim::kPi;

/// Table II: air-dried sand, Wong shear, lugged wheels of ref [20, 22].
constexpr double kTable2ConcaveRadius_m = 0.135;  ///< r_0
constexpr double kTable2GrouserThickness_m = 0.0015;  ///< l_w
constexpr double kTable2Load_N = 80.0;

/// Eq 43: area ratio of the grouser tips, 24 grousers (360 deg / 15 deg).
inline double table2_area_ratio(double grouser_height_m) {
  return kTable2GrouserThickness_m * (360.0 / 15.0) / (2.0 * kPi * (kTable2ConcaveRadius_m + grouser_height_m));
}

/// h_g = 0 is the smooth wheel of radius r_0 (no grouser tips, mu = 0).
inline Params<double> table2_params(double grouser_height_m) {
  Params<double> p;
  p[Param::kUnitWeight] = 15.729e3;
  p[Param::kCohesion] = 0.251e3;
  p[Param::kFrictionAngle] = 31.9 * wtim::kDegToRad;
  p[Param::kSinkageExponent] = 1.098;
  p[Param::kKc] = 15.6e3;
  p[Param::kKphi] = 2407.4e3;
  p[Param::kResidualShearRatio] = 0.96;
  p[Param::kPeakShearDisplacement] = 0.018;
  p[Param::kPeakShearDisplacementTangential] = 0.018;  // anisotropic variant: K_wt = K_w,
  p[Param::kPeakShearDisplacementLateral] = 0.036;     // K_wl = 2 K_w (our example)
  p[Param::kRadius] = kTable2ConcaveRadius_m + grouser_height_m;  // r = r_0 + h_g (tip radius)
  p[Param::kWidth] = 0.165;
  p[Param::kGrouserHeight] = grouser_height_m;
  p[Param::kGrouserAreaRatio] = grouser_height_m > 0.0 ? table2_area_ratio(grouser_height_m) : 0.0;
  p[Param::kThetaMA0] = 0.40;
  p[Param::kThetaMA1] = 0.50;
  p[Param::kExitB0] = -0.13;
  p[Param::kExitB1] = 0.0;
  return p;
}

/// Table III: FJS-1 lunar regolith simulant, Janosi shear.
inline void set_fjs1_soil(Params<double>* p) {
  Params<double>& s = *p;
  s[Param::kUnitWeight] = 15.68e3;
  s[Param::kCohesion] = 0.80e3;
  s[Param::kFrictionAngle] = 37.2 * wtim::kDegToRad;
  s[Param::kSinkageExponent] = 1.0;
  s[Param::kKc] = 1.37e3;
  s[Param::kKphi] = 814e3;
  s[Param::kShearModulus] = 0.020;
  s[Param::kShearModulusTangential] = 0.020;  // anisotropic variant: K_t = K,
  s[Param::kShearModulusLateral] = 0.040;     // K_l = 2 K (our example)
}

constexpr double kTable4Load_N = 64.68;

/// Table IV, wheel-A: smooth.
inline Params<double> fjs1_wheel_a_params() {
  Params<double> p;
  set_fjs1_soil(&p);
  p[Param::kRadius] = 0.092;
  p[Param::kWidth] = 0.107;
  p[Param::kThetaMA0] = 0.25;
  p[Param::kThetaMA1] = 0.50;
  p[Param::kExitB0] = -0.15;
  return p;
}

/// Table IV, wheel-B: with paddles (grousers).
inline Params<double> fjs1_wheel_b_params() {
  Params<double> p;
  set_fjs1_soil(&p);
  p[Param::kRadius] = 0.100;
  p[Param::kWidth] = 0.107;
  p[Param::kGrouserHeight] = 0.008;
  p[Param::kGrouserAreaRatio] = 0.1146;
  p[Param::kThetaMA0] = 0.30;
  p[Param::kThetaMA1] = 0.32;
  p[Param::kExitB0] = -0.20;
  return p;
}

/// Table VI: the skid-steered UGV on clay, Janosi shear (a1 = b0 = b1 = 0, as
/// in data/paper/table6_ugv_clay.toml).  The wheel load below is our
/// assumption; the paper gives none.
constexpr double kTable6AssumedLoad_N = 1470.0;  ///< about 1.2 t over 8 wheels

inline Params<double> ugv_clay_params() {
  Params<double> p;
  p[Param::kUnitWeight] = 12.7e3;
  p[Param::kCohesion] = 4.14e3;
  p[Param::kFrictionAngle] = 13.0 * wtim::kDegToRad;
  p[Param::kSinkageExponent] = 0.5;
  p[Param::kKc] = 13.19e3;
  p[Param::kKphi] = 692.15e3;
  p[Param::kShearModulus] = 0.006;
  p[Param::kShearModulusTangential] = 0.006;
  p[Param::kShearModulusLateral] = 0.012;
  p[Param::kRadius] = 0.25;
  p[Param::kWidth] = 0.246;
  p[Param::kThetaMA0] = 0.5;
  p[Param::kThetaMA1] = 0.0;
  p[Param::kExitB0] = 0.0;
  p[Param::kExitB1] = 0.0;
  return p;
}

}  // namespace wtim_mcu
