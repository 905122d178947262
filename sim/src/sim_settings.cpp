#include "wtim/sim/sim_settings.h"

#include "wtim/node/node_config.h"

namespace wtim::sim {

SimSettings read_sim_settings(const ConfigReader& r, const std::string& base_dir) {
  SimSettings s;
  const std::optional<std::string> plant = r.optional_string("sim.plant");
  if (!plant || plant->empty()) r.fail("sim.plant", "is required for --sim: the path of a [plant] config");
  s.plant_path = node::resolve_path(base_dir, *plant);
  s.ground_speed_from_plant = r.choice_or("sim.ground_speed", {"plant", "lcm"}, "plant") == "plant";
  r.reject_unknown("sim");
  return s;
}

SimSettings load_sim_settings(const std::string& node_config_path) {
  const std::size_t slash = node_config_path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : node_config_path.substr(0, slash);
  return read_sim_settings(ConfigReader::from_file(node_config_path), dir);
}

}  // namespace wtim::sim
