#include "node_test_support.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace wtim::node::test {

std::string sim_config_text_with(const std::string& from, const std::string& to) {
  std::ifstream in(sim_config_path());
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("sim.toml no longer contains '" + from + "'");
  return text.replace(at, from.size(), to);
}

NodeConfig config_from_text(const std::string& text) {
  return read_node_config(ConfigReader::from_string(text, "sim.toml"), std::string(WTIM_SOURCE_DIR) + "/data/node");
}

}  // namespace wtim::node::test
