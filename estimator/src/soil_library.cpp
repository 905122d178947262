#include "wtim/estimator/soil_library.h"

#include <climits>
#include <cstdint>
#include <optional>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "wtim/config/config_reader.h"

namespace wtim::estimator {

namespace {
constexpr const char* kSoilPrefix = "soil.";
constexpr double kRangeSigmas = 4.0;  // a literature range spans about +-2 sigma

[[noreturn]] void fail(const std::string& where, const std::string& what) { throw ConfigError(where + ": " + what); }

std::string required_string(const toml::table& t, const char* key, const std::string& where) {
  const auto v = t[key].value<std::string>();
  if (!v || v->empty()) fail(where, std::string("key '") + key + "' is required (a non-empty string)");
  return *v;
}

/// A soil parameter key such as "friction_angle_deg" -> Param.
bool soil_param(const std::string& key, Param* out) { return find_param((kSoilPrefix + key).c_str(), out); }

double number(const toml::node& n, const std::string& where, const std::string& key) {
  const auto v = n.value<double>();
  if (!v || !(n.is_integer() || n.is_floating_point()) || !std::isfinite(*v)) {
    fail(where, "key '" + key + "' must be a finite number");
  }
  return *v;
}

/// The sigma of one value (config units): its range, else the class's cv.
double spread_of(const toml::table* range, const std::string& key, double value, double cv, const std::string& where) {
  if (range != nullptr) {
    if (const toml::array* r = (*range)[key].as_array()) {
      if (r->size() != 2) fail(where, "range." + key + " must be [low, high]");
      const double lo = number(*r->get(0), where, "range." + key);
      const double hi = number(*r->get(1), where, "range." + key);
      if (!(hi > lo)) fail(where, "range." + key + " must have high > low");
      if (!(value >= lo && value <= hi)) fail(where, "range." + key + " must contain the value");
      return (hi - lo) / kRangeSigmas;
    }
  }
  if (!(cv > 0.0)) fail(where, "key '" + key + "' has neither range." + key + " nor a class cv");
  return cv * std::abs(value);
}

SoilClass parse_class(const toml::table& t, const std::string& where) {
  static const std::set<std::string> kMeta = {"id",  "number", "name",  "source",
                                              "spread_source", "cv", "range", "notes"};
  SoilClass c;
  c.id = required_string(t, "id", where);
  const std::string at = where + " (id '" + c.id + "')";
  const std::optional<std::int64_t> lcm_number = t["number"].value<std::int64_t>();
  if (!lcm_number || !t["number"].is_integer() || *lcm_number < 0 || *lcm_number > INT32_MAX) {
    fail(at, "needs 'number', a stable integer id >= 0 (the terrain class id on LCM)");
  }
  c.number = static_cast<std::int32_t>(*lcm_number);
  c.name = required_string(t, "name", at);
  c.source = required_string(t, "source", at);
  c.spread_source = required_string(t, "spread_source", at);
  const double cv = t["cv"].value<double>().value_or(0.0);
  const toml::table* range = t["range"].as_table();
  for (const auto& [k, v] : t) {
    const std::string key(k.str());
    if (kMeta.count(key) != 0) continue;
    Param p;
    if (!soil_param(key, &p)) fail(at, "key '" + key + "' is not a soil parameter or a known field");
    const double value = number(v, at, key);
    const double factor = param_info(p).config_to_si;
    c.values.push_back({p, value * factor, spread_of(range, key, value, cv, at) * factor});
  }
  if (range != nullptr) {
    for (const auto& [k, v] : *range) {
      Param p;
      if (!soil_param(std::string(k.str()), &p) || c.find(p) == nullptr) {
        fail(at, "range." + std::string(k.str()) + " has no value of its own");
      }
    }
  }
  if (c.values.empty()) fail(at, "has no soil parameter");
  return c;
}
}  // namespace

const SoilValue* SoilClass::find(Param p) const {
  for (const SoilValue& v : values) {
    if (v.id == p) return &v;
  }
  return nullptr;
}

SoilLibrary SoilLibrary::parse(const std::string& text, const std::string& source_name) {
  toml::table doc;
  try {
    doc = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source_name << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
    throw ConfigError(os.str());
  }
  for (const auto& [k, v] : doc) {
    if (k.str() != "soil") fail(source_name, "top-level key '" + std::string(k.str()) + "' is unknown (only [[soil]])");
  }
  const toml::array* list = doc["soil"].as_array();
  if (list == nullptr || list->empty()) fail(source_name, "needs [[soil]] entries");
  SoilLibrary lib;
  std::set<std::string> ids;
  std::set<std::int32_t> numbers;
  for (std::size_t i = 0; i < list->size(); ++i) {
    const toml::table* t = list->get(i)->as_table();
    const std::string where = source_name + ": [[soil]] #" + std::to_string(i + 1);
    if (t == nullptr) fail(where, "must be a table");
    SoilClass c = parse_class(*t, where);
    if (!ids.insert(c.id).second) fail(where, "id '" + c.id + "' is used twice");
    if (!numbers.insert(c.number).second) fail(where, "number " + std::to_string(c.number) + " is used twice");
    lib.classes_.push_back(std::move(c));
  }
  return lib;
}

SoilLibrary SoilLibrary::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("soil library: cannot open '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

const SoilClass* SoilLibrary::find(const std::string& id) const {
  for (const SoilClass& c : classes_) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

}  // namespace wtim::estimator

namespace wtim::estimator {

std::string default_soil_library_path() {
  for (const char* p : {WTIM_SOILS_SOURCE_PATH, WTIM_SOILS_INSTALL_PATH}) {
    if (std::ifstream(p).good()) return p;
  }
  return WTIM_SOILS_INSTALL_PATH;
}

}  // namespace wtim::estimator
