#include "scenario_log.hpp"

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "wtim/drivers/candump_log.hpp"

namespace wtim::hil {
namespace {

// The node's channel names (node/channels.h), kept here as strings so that the
// test reads what is on the wire, not what the node's headers say.
constexpr const char* kSoilEstimateChannel = "WTIM_SOIL_ESTIMATE";
constexpr const char* kHealthChannel = "WTIM_HEALTH";
constexpr const char* kTractionFfChannel = "WTIM_TRACTION_FF";
constexpr std::uint32_t kOdriveCommandMask = 0x1F;     ///< CAN Simple: id = node << 5 | command
constexpr std::uint32_t kOdriveEncoderEstimates = 0x09;

template <typename T>
bool decode_into(const lcm::LogEvent& e, std::vector<T>* out) {
  T m{};
  if (m.decode(e.data, 0, e.datalen) < 0) return false;
  out->push_back(m);
  return true;
}

void read_bus(const std::filesystem::path& path, ScenarioLog* log, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error += "cannot read " + path.string() + "; ";
    return;
  }
  drivers::CandumpReader reader(in);
  drivers::CandumpRecord r;
  for (;;) {
    const auto outcome = reader.next(r);
    if (outcome == drivers::CandumpReader::Outcome::kEnd) break;
    if (outcome == drivers::CandumpReader::Outcome::kMalformed) continue;
    if (log->bus_frames == 0) log->bus_start_ns = r.frame.timestamp_ns;
    log->bus_end_ns = r.frame.timestamp_ns;
    ++log->bus_frames;
    if (!r.frame.extended && !r.frame.remote && (r.frame.id & kOdriveCommandMask) == kOdriveEncoderEstimates) {
      log->encoder_frame_ns.push_back(r.frame.timestamp_ns);
    }
  }
  log->bus_malformed_lines = reader.malformed();
}

}  // namespace

ScenarioLog read_scenario_log(const ScenarioRun& run, std::string* error) {
  ScenarioLog log;
  error->clear();
  lcm::LogFile file(run.lcm_log.string(), "r");
  if (!file.good()) {
    *error += "cannot read " + run.lcm_log.string() + "; ";
  } else {
    while (const lcm::LogEvent* e = file.readNextEvent()) {
      ++log.lcm_events;
      bool ok = true;
      if (e->channel == kSoilEstimateChannel) ok = decode_into(*e, &log.estimates);
      if (e->channel == kHealthChannel) ok = decode_into(*e, &log.healths);
      if (e->channel == kTractionFfChannel) ok = decode_into(*e, &log.feed_forwards);
      if (!ok) *error += "undecodable " + e->channel + " message; ";
    }
  }
  read_bus(run.candump_log, &log, error);
  return log;
}

std::optional<std::int64_t> plant_frames_written(const std::filesystem::path& plant_out) {
  std::ifstream in(plant_out);
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded()) return std::nullopt;
  const nlohmann::json::json_pointer at("/bus/transport/frames_written");
  if (!summary.contains(at) || !summary.at(at).is_number_integer()) return std::nullopt;
  return summary.at(at).get<std::int64_t>();
}

std::optional<NodeLatency> node_latency(const std::filesystem::path& node_out) {
  std::ifstream in(node_out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("latency", 0) != 0) continue;
    const std::size_t at = line.find("p50 ");
    NodeLatency l;
    if (at != std::string::npos && std::sscanf(line.c_str() + at, "p50 %lf ms, p99 %lf ms", &l.p50_ms, &l.p99_ms) == 2) {
      return l;
    }
  }
  return std::nullopt;
}

namespace {

/// The node's exit-summary line ("summary: ..."), if it printed one.
std::optional<std::string> summary_line(const std::filesystem::path& node_out) {
  std::ifstream in(node_out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("summary:", 0) == 0) return line;
  }
  return std::nullopt;
}

/// The count printed just before `label` in `line` ("... 12 queue overflows").
std::optional<long long> count_before(const std::string& line, const std::string& label) {
  const std::size_t end = line.rfind(" " + label);
  if (end == std::string::npos) return std::nullopt;
  return std::strtoll(line.c_str() + line.rfind(' ', end - 1) + 1, nullptr, 10);
}

}  // namespace

std::optional<long> node_queue_overflows(const std::filesystem::path& node_out) {
  const std::optional<std::string> line = summary_line(node_out);
  if (!line) return std::nullopt;
  const std::optional<long long> n = count_before(*line, "queue overflows");
  if (!n) return std::nullopt;
  return static_cast<long>(*n);
}

std::optional<NodeFrameCounts> node_frame_counts(const std::filesystem::path& node_out) {
  const std::optional<std::string> line = summary_line(node_out);
  if (!line) return std::nullopt;
  const std::optional<long long> received = count_before(*line, "CAN frames");
  const std::optional<long long> drops = count_before(*line, "kernel drops");
  if (!received || !drops) return std::nullopt;
  return NodeFrameCounts{*received, *drops};
}

}  // namespace wtim::hil
