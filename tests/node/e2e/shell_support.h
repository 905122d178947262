// What the end-to-end tests of wtim-node share: running a shell command with
// its output captured, a scratch folder, and WTIM_REQUIRE_TOOLS.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace wtim::node::test {

/// A private network in which udpm works (see ../shared/notes/vcan-under-qemu.md);
/// the command that follows must end with a closing single quote.
inline const std::string kNetns = "unshare -rn sh -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && ";

struct ShellResult {
  int exit_code = -1;
  std::string out;  ///< stdout and stderr
};

inline ShellResult shell(const std::string& command, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt";
  const int status = std::system((command + " > " + out.string() + " 2>&1").c_str());
  ShellResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  r.out = s.str();
  return r;
}

inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / ("wtim_node_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

inline bool tools_required() {
  const char* v = std::getenv("WTIM_REQUIRE_TOOLS");
  return v != nullptr && std::string(v) == "1";
}

/// lcm-logger, ip and a private network namespace.
inline bool lcm_tools_available() {
  return std::system("command -v lcm-logger > /dev/null && command -v ip > /dev/null && "
                     "unshare -rn true > /dev/null 2>&1") == 0;
}

}  // namespace wtim::node::test
