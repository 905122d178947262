#include "rig_headroom.hpp"

#include <algorithm>
#include <cmath>
#include <vector>
#include <fstream>

#include <nlohmann/json.hpp>

namespace wtim::hil {

namespace {

/// [s] the 99th percentile (nearest rank) of publication - newest frame.
double lag_p99_s(const ScenarioLog& log) {
  std::vector<double> lags;
  lags.reserve(log.estimates.size());
  for (const soil_estimate_t& e : log.estimates) lags.push_back(static_cast<double>(e.utime - e.estimate_utime) * 1e-6);
  if (lags.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(lags.size()))) - 1;
  std::nth_element(lags.begin(), lags.begin() + static_cast<std::ptrdiff_t>(rank), lags.end());
  return lags[rank];
}

}  // namespace

std::filesystem::path slowdown_file() {
  return std::filesystem::path(WTIM_BINARY_DIR) / "hil" / "slowdown" / "slowdown.json";
}

std::optional<double> read_guest_slowdown(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("slowdown")) return std::nullopt;
  const nlohmann::json& s = j["slowdown"];
  if (!s.contains("eval_ns") || !s.contains("solve_ns")) return std::nullopt;
  return std::max(s["eval_ns"].get<double>(), s["solve_ns"].get<double>());
}

RigHeadroom measure_rig_headroom(const ScenarioLog& log, std::optional<double> guest_slowdown) {
  RigHeadroom rig;
  rig.guest_slowdown = guest_slowdown;
  rig.node_lag_p99_s = lag_p99_s(log);
  if (!log.healths.empty()) rig.queue_overflows = static_cast<long>(log.healths.back().queue_overflows);

  std::string why;
  auto add = [&](const std::string& reason) { why += (why.empty() ? "" : "; ") + reason; };
  if (guest_slowdown && *guest_slowdown > kMaxGuestSlowdown) {
    add("guest slowdown " + fixed(*guest_slowdown, 0) + "x, limit " + fixed(kMaxGuestSlowdown, 0) + "x");
  }
  if (rig.queue_overflows > 0) add("the node's queue dropped " + std::to_string(rig.queue_overflows) + " samples");
  if (rig.node_lag_p99_s > kMaxNodeLag_s) {
    add("the node fell " + fixed(rig.node_lag_p99_s, 1) + " s behind the bus (p99), limit " + fixed(kMaxNodeLag_s, 1) +
        " s");
  }
  if (!why.empty()) rig.too_slow = "rig too slow: " + why;
  return rig;
}

void check_rig(ScenarioReport& report, const ScenarioLog& log) {
  const RigHeadroom rig = measure_rig_headroom(log, read_guest_slowdown(slowdown_file()));
  report.figures["rig_guest_slowdown"] = rig.guest_slowdown ? nlohmann::json(*rig.guest_slowdown) : nlohmann::json();
  report.figures["rig_node_lag_p99_s"] = rig.node_lag_p99_s;
  report.rig_too_slow = rig.too_slow;
}

}  // namespace wtim::hil
