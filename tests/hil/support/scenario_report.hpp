// A scenario's report: its pass criteria (each with the limit written in the
// test and the value measured) and its figures, as report.json and report.md
// in the scenario's artefact folder.  hil/merge_reports.py joins the reports
// of one HIL run into one.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace wtim::hil {

struct Criterion {
  std::string name;
  std::string limit;     ///< as stated in the test, e.g. "<= 30 s bus time"
  std::string measured;  ///< e.g. "12.4 s"
  bool passed = false;
};

struct ScenarioReport {
  std::string scenario;     ///< e.g. "convergence"
  std::string description;  ///< one sentence: what runs against what
  std::string ran_on;       ///< where, if not on vcan0 (e.g. the host transport); empty: found out
  std::vector<Criterion> criteria;
  nlohmann::json figures = nlohmann::json::object();  ///< measured numbers, SI units in the keys
  /// "rig too slow: ..." when the rig fell behind (rig_headroom.hpp): then the
  /// criteria are recorded but are no verdict on the product.
  std::string rig_too_slow;

  Criterion& add(std::string name, std::string limit, std::string measured, bool passed);
  /// Writes report.json and report.md into `dir`, with where it ran (the QEMU
  /// guest under TCG or a native vcan0).
  void write(const std::filesystem::path& dir) const;
};

/// A number with `digits` decimals, for the report's text.
std::string fixed(double value, int digits);

}  // namespace wtim::hil
