// Bekker's pressure-sinkage law from bevameter plate tests,
//   p = (k_c / b + k_phi) z^n,
// fitted by weighted least squares (Ceres) to plates of two or more widths b.
// With one width only k_c / b + k_phi is seen: k_c and k_phi are then
// reported as not separable (no value), with the equivalent modulus and its
// sigma instead.  Start values: ln p = ln k_b + n ln z per width with a
// common n (linear), then k_b = k_c / b + k_phi (linear), both with Eigen.
#pragma once

#include <optional>
#include <vector>

#include "wtim/lab/soil_test_data.h"
#include "wtim/lab/soil_test_estimate.h"

namespace wtim::lab {

/// Widths closer than this ratio count as one plate.
constexpr double kDistinctWidthRatio = 1.05;

/// The distinct plate widths of `readings`, ascending (kDistinctWidthRatio).
std::vector<double> distinct_widths(const std::vector<PlateReading>& readings);
/// The index of the distinct width (of `widths`) that `b` belongs to.
int width_group(const std::vector<double>& widths, double b);

struct PlateSinkageFit {
  std::vector<double> widths_m;  ///< distinct plate widths, ascending
  bool separable = false;        ///< >= 2 distinct widths: k_c and k_phi apart
  ParamEstimate k_c, k_phi, n;   ///< soil.k_c, soil.k_phi, soil.sinkage_exponent
  /// k_c / b + k_phi at the first width [N/m^(n+2)], with sigma: what one width determines.
  double k_equivalent = 0.0, k_equivalent_std = 0.0;
  double correlation_kc_kphi = 0.0;
  FitQuality quality;
};

/// Throws std::invalid_argument when there are fewer than 3 readings or not
/// two distinct sinkages (n is then undetermined).
PlateSinkageFit fit_plate_sinkage(const std::vector<PlateReading>& readings);

}  // namespace wtim::lab
