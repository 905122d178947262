// The node's console line, for a person: the terrain class by its name in
// data/soils.toml, and the quality flags in words.  The line keeps its
// "estimate N: c = ... phi = ... K = ..." prefix, which scripts parse; the
// numbers stay in --estimates-csv and on LCM.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace wtim::node {

/// The set flags of soil_estimate_t.quality_flags as words, in bit order,
/// e.g. "converged, wheel 3 disagrees"; "none" when no flag is set, and an
/// unknown bit as "bit N".  `disagreeing_wheels` (soil_estimate_t's mask,
/// bit w for wheel_index w) names the wheels of QUALITY_WHEEL_DISAGREES.
std::string describe_quality_flags(std::int32_t flags, std::int32_t disagreeing_wheels = 0);

/// Class names by their LCM number (soil_estimate_t.terrain_class_id).
class ClassNames {
 public:
  /// From the soil library at `path`; without it every class is its number.
  explicit ClassNames(const std::string& library_path);
  /// "fjs1", "unknown" for -1, or the number when the library lacks it.
  std::string of(std::int32_t number) const;

 private:
  std::map<std::int32_t, std::string> names_;
};

}  // namespace wtim::node
