// The literature soils of data/soils.toml: each class has a stable `id`, a
// source for every entry, its parameter values and a spread (a literature
// range, taken as +-2 sigma, or a stated coefficient of variation).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wtim/params.h"

namespace wtim::estimator {

struct SoilValue {
  Param id;
  double value_si;
  double std_si;  ///< the class's spread as one sigma
};

struct SoilClass {
  std::string id;  ///< stable; never the position in the file
  std::int32_t number = -1;  ///< stable integer id: soil_estimate_t.terrain_class_id, command_t.prior_class_id
  std::string name;
  std::string source;  ///< where the values come from
  std::string spread_source;
  std::vector<SoilValue> values;

  /// The value of `p`, or nullptr when the class does not give it.
  const SoilValue* find(Param p) const;
};

class SoilLibrary {
 public:
  /// Reads and checks data/soils.toml; throws ConfigError naming the entry
  /// and key (unknown keys, duplicate ids, a value without spread or source).
  static SoilLibrary load(const std::string& path);
  static SoilLibrary parse(const std::string& text, const std::string& source_name);

  const std::vector<SoilClass>& classes() const { return classes_; }
  /// nullptr when no class has this id.
  const SoilClass* find(const std::string& id) const;

 private:
  std::vector<SoilClass> classes_;
};

/// The default data/soils.toml of the source tree or the install.
std::string default_soil_library_path();

}  // namespace wtim::estimator
