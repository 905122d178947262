#include "cli_values.h"

#include <cmath>
#include <optional>

#include <sstream>
#include <stdexcept>
#include "wtim/io/parse_number.h"

namespace wtim::cli {

namespace {
constexpr std::size_t kMaxPoints = 100000;

double parse_double(const std::string& flag, const std::string& item) {
  const std::optional<double> v = parse_finite_number(item);
  if (!v) throw std::invalid_argument(flag + ": '" + item + "' is not a finite number");
  return *v;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) parts.push_back(item);
  if (!text.empty() && text.back() == sep) parts.emplace_back();
  return parts;
}
}  // namespace

std::vector<double> parse_list(const std::string& flag, const std::string& text) {
  std::vector<double> out;
  for (const std::string& item : split(text, ',')) out.push_back(parse_double(flag, item));
  if (out.empty()) throw std::invalid_argument(flag + ": empty list");
  return out;
}

std::vector<double> parse_range(const std::string& flag, const std::string& text) {
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() == 1) return {parse_double(flag, parts[0])};
  if (parts.size() != 3) throw std::invalid_argument(flag + ": '" + text + "' is not FROM:TO:STEP");
  const double from = parse_double(flag, parts[0]), to = parse_double(flag, parts[1]);
  const double step = parse_double(flag, parts[2]);
  if (!(step > 0.0)) throw std::invalid_argument(flag + ": STEP in '" + text + "' must be > 0");
  if (to < from) throw std::invalid_argument(flag + ": TO < FROM in '" + text + "'");
  const double count = std::floor((to - from) / step + 1e-9) + 1;
  if (count > kMaxPoints) throw std::invalid_argument(flag + ": '" + text + "' has more than 100000 points");
  std::vector<double> out;
  for (int i = 0; i < static_cast<int>(count); ++i) out.push_back(from + i * step);
  return out;
}

CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return parse_finite_number(text) ? std::string() : "'" + text + "' is not a finite decimal number";
      },
      "NUMBER");
}

CLI::Validator non_negative_finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::optional<double> v = parse_finite_number(text);
        return v && *v >= 0.0 ? std::string() : "'" + text + "' is not a finite decimal number >= 0";
      },
      "NUMBER >= 0");
}

}  // namespace wtim::cli
