#include "hil_env.hpp"

#include <linux/if_arp.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace wtim::hil {
namespace {

bool env_is_one(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && std::string(v) == "1";
}

}  // namespace

bool can_interface_present(const std::string& name) {
  std::ifstream type_file("/sys/class/net/" + name + "/type");
  int type = 0;
  return static_cast<bool>(type_file >> type) && type == ARPHRD_CAN;
}

bool vcan_mandatory() { return env_is_one("WTIM_REQUIRE_VCAN") || env_is_one("WTIM_HIL_GUEST"); }

std::filesystem::path artefact_dir() {
  static const std::filesystem::path dir = [] {
    const char* v = std::getenv("WTIM_HIL_ARTEFACT_DIR");
    if (v != nullptr && *v != '\0') return std::filesystem::path(v);
    char tmpl[] = "/tmp/wtim_hil_artefacts_XXXXXX";
    const char* made = ::mkdtemp(tmpl);
    return std::filesystem::path(made != nullptr ? made : "/tmp");
  }();
  std::filesystem::create_directories(dir);
  return dir;
}

int can_receivers(const std::string& interface_name) {
  static const char* const kLists[] = {"rcvlist_all", "rcvlist_fil", "rcvlist_inv", "rcvlist_eff", "rcvlist_sff",
                                       "rcvlist_err"};
  int count = 0;
  bool any_readable = false;
  for (const char* list : kLists) {
    std::ifstream in(std::string("/proc/net/can/") + list);
    if (!in) continue;
    any_readable = true;
    std::string line;
    // Entry lines start with the device name; headers and "(no entry)" do not.
    while (std::getline(in, line)) {
      const std::size_t first = line.find_first_not_of(' ');
      if (first != std::string::npos && line.compare(first, interface_name.size() + 1, interface_name + " ") == 0) {
        ++count;
      }
    }
  }
  return any_readable ? count : -1;
}

}  // namespace wtim::hil
