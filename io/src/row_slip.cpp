#include "wtim/io/row_slip.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "wtim/kinematics.h"

namespace wtim {

namespace {
std::string cell_text(const std::optional<double>& v) { return v ? fmt::format("{}", *v) : std::string("empty"); }

bool has_column(const std::vector<std::string>& header, const char* name) {
  return std::find(header.begin(), header.end(), name) != header.end();
}
}  // namespace

double row_slip(const std::optional<double>& slip, const std::optional<double>& omega_rad_s,
                const std::optional<double>& ground_speed_m_s, const SlipDerivation& how, bool* derived) {
  *derived = false;
  if (slip) return *slip;
  if (!omega_rad_s || !ground_speed_m_s || !how.wheel_radius_m) {
    throw std::invalid_argument(fmt::format(
        "column 'slip' is empty or absent, and deriving it needs 'omega_rad_s' ({}), 'ground_speed_m_s' ({}) and "
        "the wheel radius ({})",
        cell_text(omega_rad_s), cell_text(ground_speed_m_s),
        how.wheel_radius_m ? fmt::format("{} m", *how.wheel_radius_m) : std::string("not given")));
  }
  const double s = slip_from_speeds(*omega_rad_s, *ground_speed_m_s, *how.wheel_radius_m);
  if (!(s >= -1.0 && s <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("slip derived from 'omega_rad_s' {} and 'ground_speed_m_s' {} with r = {} m is {}, outside "
                    "[-1, 1] (wheel and ground move in opposite directions)",
                    *omega_rad_s, *ground_speed_m_s, *how.wheel_radius_m, s));
  }
  *derived = true;
  return s;
}

void check_slip_columns(const std::vector<std::string>& header, const SlipDerivation& how,
                        const std::string& source_name) {
  if (how.wheel_radius_m && !(*how.wheel_radius_m > 0.0 && std::isfinite(*how.wheel_radius_m))) {
    throw std::runtime_error(
        fmt::format("{}: the wheel radius for slip from speeds is {} m, not > 0", source_name, *how.wheel_radius_m));
  }
  if (has_column(header, "slip")) return;
  const bool speeds = has_column(header, "omega_rad_s") && has_column(header, "ground_speed_m_s");
  if (speeds && how.wheel_radius_m) return;
  throw std::runtime_error(fmt::format(
      "{}: header has no 'slip' column{}", source_name,
      speeds ? ", and no wheel radius was given to derive it from 'omega_rad_s' and 'ground_speed_m_s'"
             : ", nor both 'omega_rad_s' and 'ground_speed_m_s' to derive it from"));
}

}  // namespace wtim
