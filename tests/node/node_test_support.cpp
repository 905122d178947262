#include "node_test_support.h"

#include "text_file.h"
#include "wtim/sim/sim_settings.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wtim::node::test {


NodeConfig config_from_text(const std::string& text) {
  return read_node_config(ConfigReader::from_string(text, "sim.toml"), std::string(WTIM_SOURCE_DIR) + "/data/node");
}

namespace {

void replace_once(std::string* text, const std::string& from, const std::string& to) {
  const std::size_t at = text->find(from);
  if (at == std::string::npos) throw std::logic_error("the config no longer contains '" + from + "'");
  text->replace(at, from.size(), to);
}

std::string rear_drivetrain_keys() {
  std::ostringstream s;
  s << "torque_constant_Nm_per_A = " << kRearTorqueConstant_Nm_per_A << "\ngear_ratio = " << kRearGearRatio
    << "\nefficiency = " << kRearEfficiency << "\n";
  return s.str();
}

}  // namespace

std::string sim_config_text_with(const std::string& from, const std::string& to) {
  std::string text = ::wtim::test::read_text_file(sim_config_path());
  replace_once(&text, from, to);
  return text;
}

std::string sim_plant_path() { return sim::load_sim_settings(sim_config_path()).plant_path; }

std::string mirrored_mixed_node_text() {
  std::string t = sim_config_text_with("node_ids      = [1, 2, 3, 4]",
                                       "node_ids      = [1, 2, 3, 4]\ndirection = [-1, 1, -1, 1]\n"
                                       "drivetrain = [\"front\", \"front\", \"rear\", \"rear\"]");
  replace_once(&t, "torque_constant_Nm_per_A = 0.0306 # motor K_t (the plant's drives)\ngear_ratio = 20.0\nefficiency = 0.9\n",
               "");
  return t + "\n[drivetrains.front]\ntorque_constant_Nm_per_A = 0.0306\ngear_ratio = 20.0\nefficiency = 0.9\n"
             "[drivetrains.rear]\n" + rear_drivetrain_keys();
}

void write_mirrored_mixed_plant(const std::string& plant_path) {
  std::string t = ::wtim::test::read_text_file(std::string(WTIM_SOURCE_DIR) + "/data/plant/rover4_rear_heavy.toml");
  const std::string front = "torque_constant_Nm_per_A = 0.0306\ngear_ratio = 20.0\nefficiency = 0.9\n";
  for (const char* table : {"[plant.wheels.front_left]", "[plant.wheels.rear_left]"}) {
    replace_once(&t, table, std::string(table) + "\ndirection = -1");
  }
  for (const char* table : {"[plant.wheels.rear_left]", "[plant.wheels.rear_right]"}) {
    const std::size_t at = t.find(front, t.find(table));
    if (at == std::string::npos) throw std::logic_error(std::string("no drivetrain keys under ") + table);
    t.replace(at, front.size(), rear_drivetrain_keys());
  }
  std::ofstream(plant_path) << t;
}

}  // namespace wtim::node::test
