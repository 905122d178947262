#include "wtim/config/config_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace wtim {

namespace {
std::string format_value(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

/// Every leaf key, dotted, with arrays of tables as "key[i].leaf" (the
/// paths toml++'s at_path reads).
void collect_leaf_keys(const toml::table& t, const std::string& prefix, std::vector<std::string>* out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      collect_leaf_keys(*sub, key, out);
    } else if (v.is_array_of_tables()) {
      const toml::array& tables = *v.as_array();
      for (std::size_t i = 0; i < tables.size(); ++i) {
        collect_leaf_keys(*tables.get(i)->as_table(), ConfigReader::element(key, i), out);
      }
    } else {
      out->push_back(key);
    }
  }
}
/// Levenshtein distance, for "did you mean" hints on misspelt keys.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}
}  // namespace

ConfigReader::ConfigReader(toml::table table, std::string source)
    : table_(std::move(table)), source_(std::move(source)) {}

ConfigReader ConfigReader::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("config: cannot open '" + path + "'");
  // Read at most one byte past the limit: --config /dev/zero read until
  // memory ran out.  The largest config here is a few kB.
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxConfigBytes) {
    throw ConfigError("config: '" + path + "' is larger than " + std::to_string(kMaxConfigBytes / 1024) +
                      " KiB: not a config");
  }
  return from_string(text, path);
}

ConfigReader ConfigReader::from_string(const std::string& text, const std::string& source_name) {
  try {
    return ConfigReader(toml::parse(text, source_name), source_name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source_name << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw ConfigError(os.str());
  }
}

void ConfigReader::fail(const std::string& key, const std::string& reason) const {
  throw ConfigError(source_ + ": key '" + key + "' " + reason);
}

const toml::node* ConfigReader::find(const std::string& key) const {
  const toml::node* n = table_.at_path(key).node();
  if (n != nullptr) used_.insert(key);
  return n;
}

bool ConfigReader::has(const std::string& dotted_key) const { return table_.at_path(dotted_key).node() != nullptr; }

std::optional<double> ConfigReader::optional_number(const std::string& key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::nullopt;
  std::optional<double> v = n->value<double>();
  if (!v || !(n->is_integer() || n->is_floating_point())) {
    fail(key, "must be a number, got " + format_value(*n));
  }
  if (!std::isfinite(*v)) fail(key, "must be finite, got " + format_value(*n));
  return v;
}

double ConfigReader::number(const std::string& key) const {
  const std::optional<double> v = optional_number(key);
  if (!v) fail(key, "is required but missing" + near_miss_hint(key));
  return *v;
}

std::string ConfigReader::near_miss_hint(const std::string& key) const {
  std::vector<std::string> keys;
  collect_leaf_keys(table_, "", &keys);
  for (const std::string& k : keys) {
    if (k != key && edit_distance(k, key) <= 2) return " (is '" + k + "' a misspelling of it?)";
  }
  return "";
}

double ConfigReader::number_or(const std::string& key, double fallback) const {
  return optional_number(key).value_or(fallback);
}

bool ConfigReader::boolean_or(const std::string& key, bool fallback) const {
  const toml::node* n = find(key);
  if (n == nullptr) return fallback;
  if (!n->is_boolean()) fail(key, "must be true or false, got " + format_value(*n));
  return *n->value<bool>();
}

std::optional<std::string> ConfigReader::optional_string(const std::string& key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::nullopt;
  if (!n->is_string()) fail(key, "must be a string, got " + format_value(*n));
  return *n->value<std::string>();
}

std::string ConfigReader::choice_or(const std::string& key, const std::vector<std::string>& allowed,
                                    const std::string& fallback) const {
  const std::optional<std::string> v = optional_string(key);
  if (!v) return fallback;
  for (const std::string& a : allowed) {
    if (*v == a) return *v;
  }
  std::string list;
  for (const std::string& a : allowed) list += (list.empty() ? "\"" : ", \"") + a + "\"";
  fail(key, "must be one of " + list + ", got \"" + *v + "\"");
}

std::vector<double> ConfigReader::number_array(const std::string& key, std::size_t n) const {
  const toml::node* node = find(key);
  if (node == nullptr) return {};
  const toml::array* arr = node->as_array();
  if (arr == nullptr || (n != kAnyLength && arr->size() != n)) {
    const std::string what = n == kAnyLength ? "an array of" : "an array of " + std::to_string(n);
    fail(key, "must be " + what + " numbers, got " + format_value(*node));
  }
  std::vector<double> out;
  for (const toml::node& e : *arr) {
    std::optional<double> v = e.value<double>();
    if (!v || !(e.is_integer() || e.is_floating_point()) || !std::isfinite(*v)) {
      fail(key, "must hold finite numbers, got " + format_value(*node));
    }
    out.push_back(*v);
  }
  return out;
}

std::optional<std::vector<double>> ConfigReader::optional_number_list(const std::string& key) const {
  if (find(key) == nullptr) return std::nullopt;
  return number_array(key, kAnyLength);
}

std::optional<std::int64_t> ConfigReader::optional_integer(const std::string& key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return std::nullopt;
  if (!n->is_integer()) fail(key, "must be a whole number, got " + format_value(*n));
  return *n->value<std::int64_t>();
}

std::string ConfigReader::required_string(const std::string& key) const {
  const std::optional<std::string> v = optional_string(key);
  if (!v) fail(key, "is required but missing" + near_miss_hint(key));
  if (v->empty()) fail(key, "must not be empty");
  return *v;
}

std::vector<std::string> ConfigReader::string_list(const std::string& key) const {
  const toml::node* n = find(key);
  if (n == nullptr) fail(key, "is required but missing" + near_miss_hint(key));
  const toml::array* arr = n->as_array();
  if (arr == nullptr) fail(key, "must be an array of strings, got " + format_value(*n));
  std::vector<std::string> out;
  for (const toml::node& e : *arr) {
    const std::optional<std::string> v = e.value<std::string>();
    if (!e.is_string() || !v || v->empty()) fail(key, "must hold non-empty strings, got " + format_value(*n));
    out.push_back(*v);
  }
  return out;
}

std::size_t ConfigReader::array_of_tables_size(const std::string& key) const {
  const toml::node* n = find(key);
  if (n == nullptr) return 0;
  if (!n->is_array_of_tables()) fail(key, "must be an array of tables ([[" + key + "]]), got " + format_value(*n));
  return n->as_array()->size();
}

std::vector<std::string> ConfigReader::table_keys(const std::string& table) const {
  std::vector<std::string> out;
  const toml::node* n = table.empty() ? &table_ : table_.at_path(table).node();  // "": the document's root
  if (n == nullptr) return out;
  const toml::table* t = n->as_table();
  if (t == nullptr) fail(table, "must be a table");
  for (const auto& [k, v] : *t) out.emplace_back(k.str());
  return out;
}

void ConfigReader::reject_unknown(const std::string& under) const {
  std::vector<std::string> keys;
  collect_leaf_keys(table_, "", &keys);
  const std::string prefix = under.empty() ? "" : under + ".";
  for (const std::string& k : keys) {
    if (k.rfind(prefix, 0) != 0) continue;
    if (used_.count(k) == 0) fail(k, "is not a known setting (misspelt, or in the wrong table?)");
  }
}

void ConfigReader::delegate(const std::string& table) const {
  std::vector<std::string> keys;
  collect_leaf_keys(table_, "", &keys);
  const std::string prefix = table + ".";
  for (const std::string& k : keys) {
    if (k.rfind(prefix, 0) == 0) used_.insert(k);
  }
}

}  // namespace wtim
