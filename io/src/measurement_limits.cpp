#include "wtim/io/measurement_limits.h"

#include <cmath>

#include <fmt/format.h>

namespace wtim {

namespace {
/// The reason `m` is outside the limits, or "".
std::string violation(const MeasurementLimits& l, double radius_m, const Measurement& m) {
  if (!(m.load_N <= l.max_load_N)) {
    return fmt::format("column 'load_N' has {:g}, beyond [limits] load_N = {:g}", m.load_N, l.max_load_N);
  }
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    const bool sinkage = c == static_cast<int>(Channel::kSinkage);
    const double limit = sinkage ? l.max_sinkage_radii * radius_m : l.max_abs[k];
    const char* key = sinkage ? "sinkage_radii" : kChannelColumns[k];
    if (m.value[k] && !(std::abs(*m.value[k]) <= limit)) {
      return fmt::format("column '{}' has {:g}, beyond [limits] {} ({:g})", kChannelColumns[k], *m.value[k], key, limit);
    }
    if (m.sigma[k] && !(*m.sigma[k] <= limit && *m.sigma[k] >= l.min_sigma)) {
      return fmt::format("column '{}' has {:g}, outside [{:g}, {:g}] (no sensor is finer; [limits] {})",
                         kChannelStdColumns[k], *m.sigma[k], l.min_sigma, limit, key);
    }
  }
  return "";
}
}  // namespace

void apply_limits(const MeasurementLimits& limits, double wheel_radius_m, const std::string& source_name,
                  MeasurementTable* table) {
  std::vector<Measurement> kept;
  for (Measurement& m : table->rows) {
    const std::string why = violation(limits, wheel_radius_m, m);
    if (why.empty()) {
      kept.push_back(std::move(m));
    } else {
      table->rejected.push_back({m.line, fmt::format("{}:{}: {}", source_name, m.line, why)});
    }
  }
  table->rows = std::move(kept);
}

}  // namespace wtim
