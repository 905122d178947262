// Typed, strict access to a TOML document.  Every key that is read is marked
// as used; `reject_unknown()` then names any key nobody read, so a misspelt
// key is an error instead of a silently ignored setting.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace wtim {

/// A configuration error; the message names the key and, where there is one,
/// the offending value.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& what) : std::runtime_error(what) {}
};

/// The largest config file read: 1 MiB, hundreds of times the largest here.
constexpr std::size_t kMaxConfigBytes = 1 << 20;

class ConfigReader {
 public:
  /// Parses a file.  Throws ConfigError with the file, line and reason.
  static ConfigReader from_file(const std::string& path);
  /// Parses a string (for tests and embedded defaults).
  static ConfigReader from_string(const std::string& text, const std::string& source_name);

  const std::string& source() const { return source_; }
  bool has(const std::string& dotted_key) const;

  /// A number (integer or float).  Missing and required: error naming the key.
  double number(const std::string& key) const;
  std::optional<double> optional_number(const std::string& key) const;
  double number_or(const std::string& key, double fallback) const;
  bool boolean_or(const std::string& key, bool fallback) const;
  std::optional<std::string> optional_string(const std::string& key) const;
  /// A string that must be one of `allowed`.
  std::string choice_or(const std::string& key, const std::vector<std::string>& allowed,
                        const std::string& fallback) const;
  /// An array of exactly N numbers.
  template <std::size_t N>
  std::optional<std::array<double, N>> optional_numbers(const std::string& key) const {
    const std::vector<double> v = number_array(key, N);
    if (v.empty()) return std::nullopt;
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  /// An array of finite numbers of any length (e.g. one per wheel).
  std::optional<std::vector<double>> optional_number_list(const std::string& key) const;
  /// A whole number (a TOML integer, not 1.0); nullopt if missing.
  std::optional<std::int64_t> optional_integer(const std::string& key) const;
  /// A non-empty string; missing or empty: error naming the key.
  std::string required_string(const std::string& key) const;
  /// An array of non-empty strings (e.g. one name per wheel); missing: error.
  std::vector<std::string> string_list(const std::string& key) const;
  /// The keys directly under a table, e.g. the effect names under [effects]
  /// (also an element of an array of tables: "soil[2]"; "" is the root).
  std::vector<std::string> table_keys(const std::string& table) const;

  /// The number of tables in an array of tables ([[soil]], [[terrain.patch]]);
  /// 0 if the key is absent, an error if it is something else.  Element i's
  /// keys are read as element(key, i) + ".name", e.g. "soil[2].id", and
  /// reject_unknown covers them too.
  std::size_t array_of_tables_size(const std::string& key) const;
  static std::string element(const std::string& key, std::size_t i) { return key + "[" + std::to_string(i) + "]"; }

  /// Throws ConfigError naming the first key that was never read; with
  /// `under`, only among the keys of that table (a component that reads its
  /// own table of a shared file checks just its own).
  void reject_unknown(const std::string& under = "") const;
  /// Marks every key of `table` as read: another component reads that table
  /// from the same file with its own reader (e.g. [sim], wtim::sim's).
  void delegate(const std::string& table) const;

  /// Throws ConfigError in the one format of every config error: the file,
  /// the key, and the reason (which names the value), e.g. for a range check
  /// the reader cannot know: fail("hil.efficiency", "= 1.5 must be in (0, 1]").
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const;

 private:
  ConfigReader(toml::table table, std::string source);
  const toml::node* find(const std::string& key) const;
  static constexpr std::size_t kAnyLength = static_cast<std::size_t>(-1);
  std::vector<double> number_array(const std::string& key, std::size_t n) const;
  std::string near_miss_hint(const std::string& key) const;

  toml::table table_;
  std::string source_;
  mutable std::set<std::string> used_;
};

}  // namespace wtim
