// The measurement CSV's target: bytes through parse_measurement_csv, as
// `wtim fit`, `wtim compare` and the lab read a file.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_targets.hpp"
#include "promise.hpp"
#include "wtim/io/measurement_csv.h"

namespace wtim::fuzz {
namespace {

/// Values this small in magnitude survive the writer's 10 significant digits
/// and its degree conversion without reaching the double range's edge.
constexpr double kRoundTripMagnitude = 1e15;
constexpr double kRoundTripRelative = 1e-8;

bool blank(const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; }

/// Non-blank lines after the first non-blank one (the header).
int data_lines(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  int count = -1;
  while (std::getline(in, line)) {
    if (!blank(line)) ++count;
  }
  return std::max(count, 0);
}

bool finite_or_absent(const std::optional<double>& v) { return !v || std::isfinite(*v); }

bool moderate(const Measurement& m) {
  const auto small = [](const std::optional<double>& v) { return !v || std::fabs(*v) < kRoundTripMagnitude; };
  bool all = std::fabs(m.load_N) < kRoundTripMagnitude && std::fabs(m.slip_angle_rad) < kRoundTripMagnitude &&
             small(m.time_s) && small(m.omega_rad_s) && small(m.ground_speed_m_s);
  for (int c = 0; c < kNumChannels; ++c) all = all && small(m.value[c]) && small(m.sigma[c]);
  return all;
}

bool close(double a, double b) { return std::fabs(a - b) <= kRoundTripRelative * std::max(std::fabs(a), 1e-300) + 1e-300; }

bool close(const std::optional<double>& a, const std::optional<double>& b) {
  return a.has_value() == b.has_value() && (!a || close(*a, *b));
}

}  // namespace

// A header without load_N is a std::runtime_error; after that every
// non-blank line is a row or a rejected row with a reason: none is dropped.
// A row holds finite values in their ranges, and writes and reads back the same.
int measurement_csv(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::istringstream in(text);
  MeasurementTable table;
  try {
    table = parse_measurement_csv(in, "fuzz.csv");
  } catch (const std::invalid_argument&) {
    broken("a bad cell is a rejected row, not an exception", __FILE__, __LINE__, data, size);
  } catch (const std::runtime_error& e) {
    WTIM_FUZZ_REQUIRE(std::string(e.what()).find("fuzz.csv") != std::string::npos);
    return 0;
  }
  WTIM_FUZZ_REQUIRE(static_cast<int>(table.rows.size() + table.rejected.size()) == data_lines(text));
  for (const RejectedRow& r : table.rejected) WTIM_FUZZ_REQUIRE(r.line > 1 && !r.reason.empty());
  for (const Measurement& m : table.rows) {
    WTIM_FUZZ_REQUIRE(m.slip >= -1.0 && m.slip <= 1.0);
    WTIM_FUZZ_REQUIRE(std::isfinite(m.load_N) && m.load_N > 0.0 && std::isfinite(m.slip_angle_rad));
    WTIM_FUZZ_REQUIRE(finite_or_absent(m.time_s) && finite_or_absent(m.omega_rad_s) &&
                      finite_or_absent(m.ground_speed_m_s));
    for (int c = 0; c < kNumChannels; ++c) {
      WTIM_FUZZ_REQUIRE(finite_or_absent(m.value[c]));
      WTIM_FUZZ_REQUIRE(!m.sigma[c] || (std::isfinite(*m.sigma[c]) && *m.sigma[c] > 0.0));
    }
  }

  std::vector<Measurement> rows;
  std::copy_if(table.rows.begin(), table.rows.end(), std::back_inserter(rows), moderate);
  std::ostringstream out;
  write_measurement_csv(out, rows);
  std::istringstream back_in(out.str());
  const MeasurementTable back = parse_measurement_csv(back_in, "fuzz-roundtrip.csv");
  WTIM_FUZZ_REQUIRE(back.rejected.empty() && back.rows.size() == rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Measurement& a = rows[i];
    const Measurement& b = back.rows[i];
    WTIM_FUZZ_REQUIRE(a.wheel == b.wheel && close(a.slip, b.slip) && close(a.load_N, b.load_N));
    WTIM_FUZZ_REQUIRE(close(a.slip_angle_rad, b.slip_angle_rad) && close(a.time_s, b.time_s));
    for (int c = 0; c < kNumChannels; ++c) WTIM_FUZZ_REQUIRE(close(a.value[c], b.value[c]) && close(a.sigma[c], b.sigma[c]));
  }
  return 0;
}

}  // namespace wtim::fuzz
