// The mathematical constants of the model, once.  M_PI is POSIX, not C++17,
// and strict newlib builds (the Cortex-M7) hide it.
#pragma once

namespace wtim {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

}  // namespace wtim
