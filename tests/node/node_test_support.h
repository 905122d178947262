// Shared fixtures of the node tests: the built-in sim config, and configs
// made from it with one key changed.
#pragma once

#include <string>

#include "wtim/node/node_config.h"

namespace wtim::node::test {

inline std::string sim_config_path() { return std::string(WTIM_SOURCE_DIR) + "/data/node/sim.toml"; }

/// The sim config, read from its file.
inline NodeConfig sim_config() { return load_node_config(sim_config_path()); }

/// The sim config's text with `from` replaced by `to` (which must occur).
std::string sim_config_text_with(const std::string& from, const std::string& to);

/// Reads a config text as if it were data/node/sim.toml.
NodeConfig config_from_text(const std::string& text);

}  // namespace wtim::node::test
