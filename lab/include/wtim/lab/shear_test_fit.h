// Shear strength and shear deformation from shear-box or shear-ring tests.
//  * Mohr-Coulomb envelope: the peak shear stress of each curve against its
//    normal stress, tau_peak = c + sigma_n tan(phi), linear least squares.
//  * The shear curves: all readings together, tau = (c + sigma_n tan phi) f(j),
//    with Janosi's f = 1 - exp(-j/K) (eq 22) or Wong's hump law with K_r and
//    K_w (eq 24), weighted least squares (Ceres) from the envelope's c, phi.
//    Both laws are the firmware's own functions, so K means what it means in
//    the model.  c, phi and K (or K_r, K_w) with sigma are this fit's.
#pragma once

#include <string>
#include <vector>

#include "wtim/lab/soil_test_data.h"
#include "wtim/lab/soil_test_estimate.h"
#include "wtim/params.h"

namespace wtim::lab {

struct ShearCurve {
  std::string test;  ///< label, or "sigma_n = ... Pa"
  double normal_stress_Pa = 0.0;
  double peak_shear_stress_Pa = 0.0;
  double peak_displacement_m = 0.0;
  int readings = 0;
};

struct MohrCoulombEnvelope {
  ParamEstimate cohesion, friction_angle;  ///< soil.cohesion [Pa], soil.friction_angle_deg
  double rms_Pa = 0.0;
};

struct ShearTestFit {
  ShearLaw law = ShearLaw::kJanosi;
  std::vector<ShearCurve> curves;  ///< by ascending normal stress
  MohrCoulombEnvelope envelope;
  /// soil.cohesion, soil.friction_angle_deg, then soil.shear_modulus (Janosi)
  /// or soil.residual_shear_ratio and soil.peak_shear_displacement (Wong).
  std::vector<ParamEstimate> params;
  FitQuality quality;
};

/// Throws std::invalid_argument with fewer than two curves of distinct
/// normal stress (c and phi are then not separable).
ShearTestFit fit_shear_test(const std::vector<ShearReading>& readings, ShearLaw law);

}  // namespace wtim::lab
