#include "wtim/io/measurement_csv.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "wtim/io/parse_number.h"
#include "wtim/params.h"

namespace wtim {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  for (std::string& s : cells) {  // trim
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    s = b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }
  return cells;
}

/// Parses a finite number; throws with the column and the text otherwise.
double parse_number(const std::string& column, const std::string& text) {
  const std::optional<double> v = parse_finite_number(text);
  if (!v) throw std::invalid_argument(fmt::format("column '{}' has '{}', not a finite number", column, text));
  return *v;
}

const std::vector<std::string>& known_columns() {
  static const std::vector<std::string> cols = {"slip",          "slip_angle_deg", "load_N",           "drawbar_N",
                                                "lateral_N",     "torque_Nm",      "sinkage_m",        "omega_rad_s",
                                                "time_s",        "wheel",          "group",            "ground_speed_m_s", "drawbar_std_N",
                                                "lateral_std_N", "torque_std_Nm",  "sinkage_std_m",
                                                kSlipStdColumn,  kOmegaStdColumn,  kGroundSpeedStdColumn,
                                                kLoadStdColumn,  kSlipAngleStdColumn};
  return cols;
}

class RowParser {
 public:
  RowParser(const std::vector<std::string>& header, const std::vector<std::string>& cells)
      : header_(header), cells_(cells) {}
  std::optional<double> get(const std::string& col) const {
    for (std::size_t i = 0; i < header_.size(); ++i) {
      if (header_[i] == col) {
        if (i >= cells_.size() || cells_[i].empty()) return std::nullopt;
        return parse_number(col, cells_[i]);
      }
    }
    return std::nullopt;
  }
  /// The cell as text (a label), absent when the column is or the cell is empty.
  std::optional<std::string> text(const std::string& col) const {
    for (std::size_t i = 0; i < header_.size(); ++i) {
      if (header_[i] == col) return i < cells_.size() && !cells_[i].empty() ? std::optional(cells_[i]) : std::nullopt;
    }
    return std::nullopt;
  }
  double required(const std::string& col) const {
    const auto v = get(col);
    if (!v) throw std::invalid_argument(fmt::format("column '{}' is empty", col));
    return *v;
  }

 private:
  const std::vector<std::string>& header_;
  const std::vector<std::string>& cells_;
};

void check_sample(const Measurement& m) {
  if (!(m.slip >= -1.0 && m.slip <= 1.0)) {
    throw std::invalid_argument(fmt::format("column 'slip' has {}, outside [-1, 1]", m.slip));
  }
  if (!(m.load_N > 0.0)) throw std::invalid_argument(fmt::format("column 'load_N' has {}, not > 0", m.load_N));
  for (int c = 0; c < kNumChannels; ++c) {
    if (m.sigma[c] && !(*m.sigma[c] > 0.0)) {
      throw std::invalid_argument(fmt::format("column '{}' has {}, not > 0", kChannelStdColumns[c], *m.sigma[c]));
    }
  }
}

/// The inputs' std columns: each absent, or > 0 (a zero std is no statement
/// of noise: leave the cell empty for an exact input).
InputStd parse_input_std(const RowParser& row) {
  const auto positive = [&row](const char* column) {
    const std::optional<double> v = row.get(column);
    if (v && !(*v > 0.0)) throw std::invalid_argument(fmt::format("column '{}' has {}, not > 0", column, *v));
    return v;
  };
  InputStd in;
  in.slip = positive(kSlipStdColumn);
  in.omega_rad_s = positive(kOmegaStdColumn);
  in.ground_speed_m_s = positive(kGroundSpeedStdColumn);
  in.load_N = positive(kLoadStdColumn);
  if (const auto deg = positive(kSlipAngleStdColumn)) in.slip_angle_rad = *deg * kDegToRad;
  return in;
}

/// The wheel column holds a whole number.  Checked before the cast: casting
/// an out-of-range double such as 4e10 to int is undefined behaviour (found
/// by fuzz_measurement_csv).
int wheel_index(const std::optional<double>& cell) {
  if (!cell) return 0;
  if (!(*cell == std::trunc(*cell) && std::fabs(*cell) <= std::numeric_limits<int>::max())) {
    throw std::invalid_argument(fmt::format("column 'wheel' has {}, not a whole number within int", *cell));
  }
  return static_cast<int>(*cell);
}

Measurement parse_row(const std::vector<std::string>& header, const std::vector<std::string>& cells, int line,
                      const SlipDerivation& how) {
  if (cells.size() != header.size()) {
    throw std::invalid_argument(fmt::format("has {} cells, the header has {}", cells.size(), header.size()));
  }
  const RowParser row(header, cells);
  Measurement m;
  m.line = line;
  m.omega_rad_s = row.get("omega_rad_s");
  m.ground_speed_m_s = row.get("ground_speed_m_s");
  m.slip = row_slip(row.get("slip"), m.omega_rad_s, m.ground_speed_m_s, how, &m.slip_derived);
  m.slip_angle_rad = row.get("slip_angle_deg").value_or(0.0) * kDegToRad;
  m.load_N = row.required("load_N");
  m.time_s = row.get("time_s");
  m.wheel = wheel_index(row.get("wheel"));
  m.group = row.text("group");
  for (int c = 0; c < kNumChannels; ++c) {
    m.value[c] = row.get(kChannelColumns[c]);
    m.sigma[c] = row.get(kChannelStdColumns[c]);
  }
  m.input_std = parse_input_std(row);
  check_sample(m);
  return m;
}

/// The report says where slip came from when any row derived it.
void note_derived_slip(const SlipDerivation& how, MeasurementTable* table) {
  const auto derived = std::count_if(table->rows.begin(), table->rows.end(),
                                     [](const Measurement& m) { return m.slip_derived; });
  if (derived == 0) return;
  table->notes.push_back(fmt::format(
      "slip of {} rows derived from omega_rad_s and ground_speed_m_s with wheel radius {} m (eq 20)", derived,
      *how.wheel_radius_m));
  // 0 / 0: slip_from_speeds says 0 by convention, which is no measurement of
  // slip; the rows are kept, but never without a word.
  std::string lines;
  int at_rest = 0;
  for (const Measurement& m : table->rows) {
    if (!m.slip_derived || *m.omega_rad_s != 0.0 || *m.ground_speed_m_s != 0.0) continue;
    lines += (at_rest++ == 0 ? "" : ", ") + std::to_string(m.line);
  }
  if (at_rest > 0) {
    table->notes.push_back(fmt::format("{} rows of a wheel at rest (omega_rad_s 0, ground_speed_m_s 0) got slip 0 by "
                                       "convention, lines {}",
                                       at_rest, lines));
  }
}

}  // namespace

MeasurementTable parse_measurement_csv(std::istream& in, const std::string& source_name, const SlipDerivation& slip) {
  MeasurementTable table;
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  while (header.empty() && std::getline(in, line)) {
    ++line_no;
    // A UTF-8 byte-order mark (spreadsheets write one) would hide the first column's name.
    constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
    if (line_no == 1 && line.compare(0, kUtf8Bom.size(), kUtf8Bom) == 0) line.erase(0, kUtf8Bom.size());
    if (line.find_first_not_of(" \t\r") != std::string::npos) header = split_csv_line(line);
  }
  for (std::size_t i = 0; i < header.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (header[i] == header[j]) {
        throw std::runtime_error(fmt::format("{}: header names column '{}' twice (columns {} and {}): which one is meant?",
                                             source_name, header[i], j + 1, i + 1));
      }
    }
  }
  if (std::find(header.begin(), header.end(), "load_N") == header.end()) {
    throw std::runtime_error(fmt::format("{}: header has no 'load_N' column", source_name));
  }
  check_slip_columns(header, slip, source_name);
  for (const std::string& h : header) {
    bool known = false;
    for (const std::string& k : known_columns()) known = known || h == k;
    if (!known) table.notes.push_back(fmt::format("column '{}' is not used and was ignored", h));
  }
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
    try {
      table.rows.push_back(parse_row(header, split_csv_line(line), line_no, slip));
    } catch (const std::invalid_argument& e) {
      table.rejected.push_back({line_no, fmt::format("{}:{}: {}", source_name, line_no, e.what())});
    }
  }
  note_derived_slip(slip, &table);
  return table;
}

MeasurementTable read_measurement_csv(const std::string& path, const SlipDerivation& slip) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open measurement CSV '" + path + "'");
  return parse_measurement_csv(in, path, slip);
}

void write_measurement_csv(std::ostream& out, const std::vector<Measurement>& rows) {
  std::array<bool, kNumChannels> has_value{}, has_sigma{};
  bool has_time = false, has_omega = false, has_speed = false;
  std::array<bool, 5> has_input_std{};
  const auto input_cells = [](const Measurement& m) {
    const InputStd& in = m.input_std;
    const std::optional<double> deg =
        in.slip_angle_rad ? std::optional<double>(*in.slip_angle_rad / kDegToRad) : std::nullopt;
    return std::array<std::optional<double>, 5>{in.slip, in.omega_rad_s, in.ground_speed_m_s, in.load_N, deg};
  };
  static constexpr std::array<const char*, 5> kInputStdColumns = {kSlipStdColumn, kOmegaStdColumn,
                                                                   kGroundSpeedStdColumn, kLoadStdColumn,
                                                                   kSlipAngleStdColumn};
  for (const Measurement& m : rows) {
    const auto in = input_cells(m);
    for (std::size_t k = 0; k < in.size(); ++k) has_input_std[k] = has_input_std[k] || in[k].has_value();
    for (int c = 0; c < kNumChannels; ++c) {
      has_value[c] = has_value[c] || m.value[c].has_value();
      has_sigma[c] = has_sigma[c] || m.sigma[c].has_value();
    }
    has_time = has_time || m.time_s.has_value();
    has_omega = has_omega || m.omega_rad_s.has_value();
    has_speed = has_speed || m.ground_speed_m_s.has_value();
  }
  const auto cell = [](const std::optional<double>& v) { return v ? fmt::format("{:.10g}", *v) : std::string(); };
  std::string header = has_time ? "time_s,wheel," : "wheel,";
  header += "slip,slip_angle_deg,load_N";
  for (int c = 0; c < kNumChannels; ++c) {
    if (has_value[c]) header += std::string(",") + kChannelColumns[c];
  }
  if (has_omega) header += ",omega_rad_s";
  if (has_speed) header += ",ground_speed_m_s";
  for (int c = 0; c < kNumChannels; ++c) {
    if (has_sigma[c]) header += std::string(",") + kChannelStdColumns[c];
  }
  for (std::size_t k = 0; k < has_input_std.size(); ++k) {
    if (has_input_std[k]) header += std::string(",") + kInputStdColumns[k];
  }
  out << header << "\n";
  for (const Measurement& m : rows) {
    std::string row = has_time ? cell(m.time_s) + "," : std::string();
    row += fmt::format("{},{:.10g},{:.10g},{:.10g}", m.wheel, m.slip, m.slip_angle_rad / kDegToRad, m.load_N);
    for (int c = 0; c < kNumChannels; ++c) {
      if (has_value[c]) row += "," + cell(m.value[c]);
    }
    if (has_omega) row += "," + cell(m.omega_rad_s);
    if (has_speed) row += "," + cell(m.ground_speed_m_s);
    for (int c = 0; c < kNumChannels; ++c) {
      if (has_sigma[c]) row += "," + cell(m.sigma[c]);
    }
    const auto in = input_cells(m);
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (has_input_std[k]) row += "," + cell(in[k]);
    }
    out << row << "\n";
  }
}

}  // namespace wtim
