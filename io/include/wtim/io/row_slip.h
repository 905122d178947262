// The slip of one measurement row: the `slip` cell when it has a value,
// else eq 20 from the row's `omega_rad_s` and `ground_speed_m_s` and the
// wheel radius (wtim::slip_from_speeds, the one place for that formula).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace wtim {

/// What the reader needs to derive slip from speeds.
struct SlipDerivation {
  std::optional<double> wheel_radius_m;  ///< r [m] of eq 20; without it slip cannot be derived
};

/// The row's slip.  Throws std::invalid_argument naming the columns and
/// values when there is no slip and it cannot be derived, or when the
/// derived slip lies outside [-1, 1].  Sets *derived when it was derived.
double row_slip(const std::optional<double>& slip, const std::optional<double>& omega_rad_s,
                const std::optional<double>& ground_speed_m_s, const SlipDerivation& how, bool* derived);

/// Throws std::runtime_error (naming the file) when a header can give no
/// slip at all: no `slip` column, and not both speed columns with a radius.
void check_slip_columns(const std::vector<std::string>& header, const SlipDerivation& how,
                        const std::string& source_name);

}  // namespace wtim
