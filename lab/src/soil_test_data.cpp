#include "wtim/lab/soil_test_data.h"

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "wtim/io/parse_number.h"

namespace wtim::lab {

namespace {

/// Cells of one line, trimmed.  The soil-test files hold numbers and plain
/// labels only, so no quoting is supported (a quote is an error, below).
std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    out.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

/// What a numeric column must satisfy, in words for the error.
constexpr double kNoLimit = 1e308;

struct NumberRule {
  const char* column;
  bool required;
  std::function<bool(double)> ok;
  const char* must_be;
  /// The physical range, checked after `ok`: a value that passes "> 0" can
  /// still be absurd (a plate of 1e-200 m crashed the covariance's SVD).
  double min = -kNoLimit, max = kNoLimit;
  const char* physical = "";
};

/// One data row by column name; throws std::invalid_argument naming the column and value.
class Row {
 public:
  Row(const std::map<std::string, std::size_t>& index, std::vector<std::string> cells)
      : index_(index), cells_(std::move(cells)) {}

  std::optional<double> number(const NumberRule& rule) const {
    const auto it = index_.find(rule.column);
    const std::string text = it == index_.end() ? std::string() : cells_[it->second];
    if (text.empty()) {
      if (rule.required) throw std::invalid_argument(fmt::format("column '{}' is empty", rule.column));
      return std::nullopt;
    }
    const std::optional<double> v = parse_finite_number(text);
    if (!v) throw std::invalid_argument(fmt::format("column '{}' has '{}', not a finite number", rule.column, text));
    if (!rule.ok(*v))
      throw std::invalid_argument(fmt::format("column '{}' has {}, must be {}", rule.column, text, rule.must_be));
    if (!(*v >= rule.min && *v <= rule.max)) {
      throw std::invalid_argument(fmt::format("column '{}' has {}, outside the physical range [{:g}, {:g}] ({})",
                                              rule.column, text, rule.min, rule.max, rule.physical));
    }
    return v;
  }
  std::string label(const char* column) const {
    const auto it = index_.find(column);
    return it == index_.end() ? std::string() : cells_[it->second];
  }

 private:
  const std::map<std::string, std::size_t>& index_;
  std::vector<std::string> cells_;
};

const auto kPositive = [](double v) { return v > 0.0; };
const auto kNonNegative = [](double v) { return v >= 0.0; };
const auto kAny = [](double) { return true; };

template <typename Reading>
SoilTestTable<Reading> parse_table(std::istream& in, const std::string& source, const std::vector<NumberRule>& rules,
                                   const std::function<Reading(const Row&)>& make) {
  SoilTestTable<Reading> table;
  table.source = source;
  std::string line;
  int line_no = 0;
  std::map<std::string, std::size_t> index;
  while (index.empty() && std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> header = cells_of(line);
    for (std::size_t i = 0; i < header.size(); ++i) {
      bool known = header[i] == "test";
      for (const NumberRule& r : rules) known = known || header[i] == r.column;
      if (!known) throw std::runtime_error(fmt::format("{}: line {}: unknown column '{}'", source, line_no, header[i]));
      if (!index.emplace(header[i], i).second) {
        throw std::runtime_error(fmt::format("{}: line {}: column '{}' appears twice", source, line_no, header[i]));
      }
    }
  }
  if (index.empty()) throw std::runtime_error(source + ": no header row");
  for (const NumberRule& r : rules) {
    if (r.required && index.count(r.column) == 0) {
      throw std::runtime_error(fmt::format("{}: header lacks the required column '{}'", source, r.column));
    }
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<std::string> cells = cells_of(line);
    try {
      if (line.find('"') != std::string::npos) throw std::invalid_argument("has a quote; quoting is not supported");
      if (cells.size() != index.size()) {
        throw std::invalid_argument(fmt::format("has {} cells, the header {}", cells.size(), index.size()));
      }
      Reading r = make(Row(index, std::move(cells)));
      r.line = line_no;
      table.rows.push_back(std::move(r));
    } catch (const std::invalid_argument& e) {
      table.rejected.push_back({line_no, fmt::format("{}: line {}: {}", source, line_no, e.what())});
    }
  }
  return table;
}

std::ifstream open(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  return in;
}

// Physical ranges no soil test leaves: plates of 1 mm to 10 m, sinkage and
// shear travel up to 10 m, stresses up to 1 GPa (rock is ~0.1 GPa).
constexpr double kMaxStress_Pa = 1e9;
const NumberRule kWidth{"plate_width_m", true, kPositive, "> 0", 1e-3, 10.0, "a plate of 1 mm to 10 m"};
const NumberRule kSinkage{"sinkage_m", true, kPositive, "> 0", 0.0, 10.0, "up to 10 m"};
const NumberRule kPressure{"pressure_Pa", true, kPositive, "> 0", 0.0, kMaxStress_Pa, "up to 1 GPa"};
const NumberRule kPressureStd{"pressure_std_Pa", false, kPositive, "> 0", 0.0, kMaxStress_Pa, "up to 1 GPa"};
const NumberRule kNormal{"normal_stress_Pa", true, kPositive, "> 0", 0.0, kMaxStress_Pa, "up to 1 GPa"};
const NumberRule kDisplacement{"shear_displacement_m", true, kNonNegative, ">= 0", 0.0, 10.0, "up to 10 m"};
const NumberRule kShear{"shear_stress_Pa", true, kAny, "finite", -kMaxStress_Pa, kMaxStress_Pa, "up to 1 GPa"};
const NumberRule kShearStd{"shear_stress_std_Pa", false, kPositive, "> 0", 0.0, kMaxStress_Pa, "up to 1 GPa"};

}  // namespace

PlateTable parse_plate_csv(std::istream& in, const std::string& source_name) {
  return parse_table<PlateReading>(in, source_name, {kWidth, kSinkage, kPressure, kPressureStd}, [](const Row& row) {
    PlateReading r;
    r.test = row.label("test");
    r.plate_width_m = *row.number(kWidth);
    r.sinkage_m = *row.number(kSinkage);
    r.pressure_Pa = *row.number(kPressure);
    r.pressure_std_Pa = row.number(kPressureStd);
    return r;
  });
}

ShearTable parse_shear_csv(std::istream& in, const std::string& source_name) {
  return parse_table<ShearReading>(in, source_name, {kNormal, kDisplacement, kShear, kShearStd}, [](const Row& row) {
    ShearReading r;
    r.test = row.label("test");
    r.normal_stress_Pa = *row.number(kNormal);
    r.shear_displacement_m = *row.number(kDisplacement);
    r.shear_stress_Pa = *row.number(kShear);
    r.shear_stress_std_Pa = row.number(kShearStd);
    return r;
  });
}

PlateTable read_plate_csv(const std::string& path) {
  std::ifstream in = open(path);
  return parse_plate_csv(in, path);
}

ShearTable read_shear_csv(const std::string& path) {
  std::ifstream in = open(path);
  return parse_shear_csv(in, path);
}

}  // namespace wtim::lab
