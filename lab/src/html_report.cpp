#include "wtim/lab/html_report.h"

#include <cstdlib>
#include <filesystem>

namespace wtim::lab {

std::string report_script_path() {
  if (const char* dir = std::getenv("WTIM_DATA_DIR")) {  // a moved install (soil_library.cpp)
    const std::string p = std::string(dir) + "/make_report.py";
    if (std::filesystem::exists(p)) return p;
  }
  for (const char* p : {WTIM_LAB_REPORT_SOURCE_PATH, WTIM_LAB_REPORT_INSTALL_PATH}) {
    if (std::filesystem::exists(p)) return p;
  }
  return WTIM_LAB_REPORT_SOURCE_PATH;
}

bool write_html_report(const std::string& dir, const std::string& python, std::string* error) {
  const std::string script = report_script_path();
  if (!std::filesystem::exists(script)) {
    *error = "report script '" + script + "' not found";
    return false;
  }
  const std::string cmd = "'" + python + "' '" + script + "' '" + dir + "'";
  if (std::system(cmd.c_str()) != 0) {
    *error = "'" + cmd + "' failed (needs Python 3 with matplotlib: Debian python3-matplotlib)";
    return false;
  }
  return true;
}

}  // namespace wtim::lab
