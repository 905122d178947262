#include "scenario_report.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace wtim::hil {
namespace {

std::string where_it_ran() {
  const char* guest = std::getenv("WTIM_HIL_GUEST");
  if (guest != nullptr && std::string(guest) == "1") {
    return "QEMU guest under software emulation (TCG, hil/vcan_guest.sh): timings are not representative of hardware";
  }
  return "native vcan0 on this machine";
}

}  // namespace

Criterion& ScenarioReport::add(std::string name, std::string limit, std::string measured, bool passed) {
  criteria.push_back({std::move(name), std::move(limit), std::move(measured), passed});
  return criteria.back();
}

void ScenarioReport::write(const std::filesystem::path& dir) const {
  nlohmann::json j;
  j["scenario"] = scenario;
  j["description"] = description;
  const std::string where = ran_on.empty() ? where_it_ran() : ran_on;
  j["ran_on"] = where;
  j["figures"] = figures;
  bool all = true;
  for (const Criterion& c : criteria) {
    j["criteria"].push_back({{"name", c.name}, {"limit", c.limit}, {"measured", c.measured}, {"passed", c.passed}});
    all = all && c.passed;
  }
  j["rig_too_slow"] = rig_too_slow;
  j["passed"] = all && rig_too_slow.empty();
  std::ofstream(dir / "report.json") << j.dump(2) << "\n";

  std::ofstream md(dir / "report.md");
  md << "## HIL scenario: " << scenario << "\n\n" << description << "\n\nRan on: " << where << ".\n\n";
  if (!rig_too_slow.empty()) md << "**" << rig_too_slow << "**: the criteria below are no verdict on the product.\n\n";
  md << "| criterion | limit | measured | |\n|---|---|---|---|\n";
  for (const Criterion& c : criteria) {
    md << "| " << c.name << " | " << c.limit << " | " << c.measured << " | " << (c.passed ? "pass" : "**FAIL**")
       << " |\n";
  }
  md << "\n| figure | value |\n|---|---|\n";
  for (const auto& [key, value] : figures.items()) md << "| " << key << " | " << value.dump() << " |\n";
}

std::string fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, value);
  return buf;
}

}  // namespace wtim::hil
