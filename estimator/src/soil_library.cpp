#include "wtim/estimator/soil_library.h"

#include <array>
#include <climits>
#include <cstdint>
#include <optional>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "wtim/config/config_reader.h"

namespace wtim::estimator {

namespace {
constexpr const char* kSoilPrefix = "soil.";
constexpr const char* kSoilArray = "soil";
constexpr double kRangeSigmas = 4.0;  // a literature range spans about +-2 sigma

/// A soil parameter key such as "friction_angle_deg" -> Param.
bool soil_param(const std::string& key, Param* out) { return find_param((kSoilPrefix + key).c_str(), out); }

/// The sigma of one value (config units): its range, else the class's cv.
/// `at` is the class's path in the file, e.g. "soil[2]".
double spread_of(const ConfigReader& doc, const std::string& at, const std::string& key, double value, double cv) {
  const std::string range_key = at + ".range." + key;
  if (doc.has(range_key)) {
    const std::optional<std::array<double, 2>> r = doc.optional_numbers<2>(range_key);
    const double lo = (*r)[0], hi = (*r)[1];
    if (!(hi > lo)) doc.fail(range_key, "must have high > low");
    if (!(value >= lo && value <= hi)) doc.fail(range_key, "must contain the value " + std::to_string(value));
    return (hi - lo) / kRangeSigmas;
  }
  if (!(cv > 0.0)) doc.fail(at + "." + key, "has neither range." + key + " nor a class cv");
  return cv * std::abs(value);
}

SoilClass parse_class(const ConfigReader& doc, const std::string& at) {
  static const std::set<std::string> kMeta = {"id",  "number", "name",  "source",
                                              "spread_source", "cv", "range", "notes"};
  SoilClass c;
  c.id = doc.required_string(at + ".id");
  const std::optional<std::int64_t> lcm_number = doc.optional_integer(at + ".number");
  if (!lcm_number || *lcm_number < 0 || *lcm_number > INT32_MAX) {
    doc.fail(at + ".number", "is required: a stable integer id >= 0 (the terrain class id on LCM)");
  }
  c.number = static_cast<std::int32_t>(*lcm_number);
  c.name = doc.required_string(at + ".name");
  c.source = doc.required_string(at + ".source");
  c.spread_source = doc.required_string(at + ".spread_source");
  doc.optional_string(at + ".notes");
  const double cv = doc.number_or(at + ".cv", 0.0);
  for (const std::string& key : doc.table_keys(at)) {
    if (kMeta.count(key) != 0) continue;
    Param p;
    if (!soil_param(key, &p)) doc.fail(at + "." + key, "is not a soil parameter or a known field");
    const double value = doc.number(at + "." + key);
    const double factor = param_info(p).config_to_si;
    c.values.push_back({p, value * factor, spread_of(doc, at, key, value, cv) * factor});
  }
  for (const std::string& key : doc.table_keys(at + ".range")) {
    Param p;
    if (!soil_param(key, &p) || c.find(p) == nullptr) doc.fail(at + ".range." + key, "has no value of its own");
  }
  if (c.values.empty()) doc.fail(at, "has no soil parameter");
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
  const ConfigReader doc = ConfigReader::from_string(text, source_name);
  const std::size_t n = doc.array_of_tables_size(kSoilArray);
  if (n == 0) throw ConfigError(source_name + ": needs [[soil]] entries");
  SoilLibrary lib;
  std::set<std::string> ids;
  std::set<std::int32_t> numbers;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = ConfigReader::element(kSoilArray, i);
    SoilClass c = parse_class(doc, at);
    if (!ids.insert(c.id).second) doc.fail(at + ".id", "= '" + c.id + "' is used twice");
    if (!numbers.insert(c.number).second) doc.fail(at + ".number", "= " + std::to_string(c.number) + " is used twice");
    lib.classes_.push_back(std::move(c));
  }
  doc.reject_unknown();  // e.g. a top-level key, or a misspelt one in a class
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
  // An installed tree that was moved (cmake --install --prefix, the Python
  // package) says where its share/wtim is.
  if (const char* dir = std::getenv("WTIM_DATA_DIR")) {
    const std::string p = std::string(dir) + "/soils.toml";
    if (std::ifstream(p).good()) return p;
  }
  for (const char* p : {WTIM_SOILS_SOURCE_PATH, WTIM_SOILS_INSTALL_PATH}) {
    if (std::ifstream(p).good()) return p;
  }
  return WTIM_SOILS_INSTALL_PATH;
}

}  // namespace wtim::estimator
