// What one row of the parameter table says about a parameter: how it is
// named and scaled at the edges, where it may physically lie, where a fitted
// value is plausible, how wide the fit's weak prior is and how well the user
// needs it known.  The core parameters (params.h) and every effect module's
// (effects/*.h, kParams) are declared with the same struct, so that config
// reading, validation, the fit, the lab and the LCM ids all read one table.
// All values are SI; `unit` and `config_to_si` describe the config key.
#pragma once

#include <cmath>

namespace wtim {

/// A closed interval [lower, upper] in SI units.
struct Range {
  double lower;
  double upper;

  constexpr bool contains(double v) const { return v >= lower && v <= upper; }
  constexpr double width() const { return upper - lower; }
};

/// The weak prior's standard deviation around a start value v:
/// max(relative * |v|, floor_si).  A relative width scales with the soil
/// (clay's c is 100x sand's); the floor keeps a value near zero free.
struct PriorWidth {
  double floor_si;
  double relative;

  double sigma_at(double value_si) const {
    const double scaled = relative * std::abs(value_si);
    return scaled > floor_si ? scaled : floor_si;
  }
};

/// How well the user needs a parameter known, as a 2-sigma half width:
/// max(absolute_si, relative * |v|).  Both zero: no target is stated.
struct AccuracyTarget {
  double absolute_si;
  double relative;

  constexpr bool stated() const { return absolute_si > 0.0 || relative > 0.0; }
  double two_sigma_at(double value_si) const {
    const double scaled = relative * std::abs(value_si);
    return scaled > absolute_si ? scaled : absolute_si;
  }
};

/// One parameter's row.  For an effect module `path` is
/// "effects.<name>.<key>", and `default_si` is its value when the config's
/// [effects.<name>] table does not give one; a core parameter's default is 0
/// (the config always gives it, or it is unused).
struct ParamSpec {
  const char* path;     ///< dotted config path, e.g. "soil.friction_angle_deg"
  const char* unit;     ///< the config key's unit, e.g. "deg", "Pa", "m", "-"
  double config_to_si;  ///< SI value = config value * config_to_si
  double default_si;    ///< see above
  Range bounds;         ///< physical bounds: validation of effects, the fit's box
  Range plausible;      ///< where a fitted value makes physical sense (the lab judges by it)
  PriorWidth prior;     ///< the fit's weak prior
  AccuracyTarget accuracy;  ///< 2 sigma that `identifiable` aims at; {0, 0}: none
};

/// No accuracy target stated.
inline constexpr AccuracyTarget kNoAccuracyTarget{0.0, 0.0};

/// The prior floor of a parameter with no scale of its own: 1/1000 of its bounds.
constexpr PriorWidth relative_prior_in(const Range& bounds) { return PriorWidth{1e-3 * bounds.width(), 1.0}; }

}  // namespace wtim
