// Generates the LCM parameter ids from the one parameter table (firmware_lib
// params.h, kParamInfo: the core parameters, then each registered effect's),
// as PX4 EKF2 generates its state layout from one source:
//   gen_param_ids <out.hpp> <out.json>
// writes wtim/param_ids.hpp (the ids as C++ constants) and param_ids.json
// (the same rows for scripts).  The id of a parameter is its index in
// wtim::Param; a .lcm file holds no copy.  soil_estimate_t carries values in
// SI units, so an id's name and unit are those of the SI value: the config
// key soil.friction_angle_deg becomes PARAM_FRICTION_ANGLE in rad.
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <string>

#include "wtim/params.h"

namespace {

/// The unit of the SI value; a non-SI config unit must be listed here.
bool si_unit(const wtim::ParamInfo& info, std::string* out) {
  const std::string unit = info.unit;
  if (info.config_to_si == 1.0) {
    *out = unit;
    return true;
  }
  if (unit == "deg" && info.config_to_si == wtim::kDegToRad) {
    *out = "rad";
    return true;
  }
  return false;
}

/// "soil.friction_angle_deg" -> "PARAM_FRICTION_ANGLE", "model.theta_m.0" ->
/// "PARAM_THETA_M_0", "effects.rut.depth_m" -> "PARAM_RUT_DEPTH_M": the path
/// without its table, with a _deg suffix dropped (the value is SI).
std::string id_name(const wtim::ParamInfo& info) {
  std::string path = info.path;
  const std::string::size_type dot = path.find('.');
  std::string rest = path.substr(dot + 1);
  const std::string deg = "_deg";
  if (rest.size() > deg.size() && rest.compare(rest.size() - deg.size(), deg.size(), deg) == 0) {
    rest.resize(rest.size() - deg.size());
  }
  std::string name = "PARAM_";
  for (char c : rest) name += c == '.' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return name;
}

bool write_header(const std::string& path) {
  std::ofstream out(path);
  out << "// Generated at build time by lcmtypes/param_ids/gen_param_ids.cpp from the parameter\n"
         "// table (firmware_lib wtim/params.h, kParamInfo).  Do not edit.\n"
         "//\n"
         "// The ids of soil_estimate_t.extra_param_id: the index of each parameter in\n"
         "// wtim::Param, the core parameters first, then each registered effect's in\n"
         "// registry order.  Values travel in the SI unit named beside each id.\n"
         "#pragma once\n\n#include <cstdint>\n\nnamespace wtim::param_id {\n\n";
  for (const wtim::ParamInfo& info : wtim::kParamInfo) {
    std::string unit;
    si_unit(info, &unit);
    out << "inline constexpr std::int32_t " << id_name(info) << " = " << static_cast<int>(info.id) << ";  // "
        << info.path << " [" << unit << "]\n";
  }
  out << "\ninline constexpr std::int32_t kCount = " << wtim::kNumParams << ";\n\n";
  out << "struct Entry {\n  std::int32_t id;\n  const char* name;\n  const char* path;\n  const char* si_unit;\n};\n\n";
  out << "inline constexpr Entry kAll[kCount] = {\n";
  for (const wtim::ParamInfo& info : wtim::kParamInfo) {
    std::string unit;
    si_unit(info, &unit);
    out << "    {" << static_cast<int>(info.id) << ", \"" << id_name(info) << "\", \"" << info.path << "\", \"" << unit
        << "\"},\n";
  }
  out << "};\n\n}  // namespace wtim::param_id\n";
  return static_cast<bool>(out);
}

bool write_json(const std::string& path) {
  std::ofstream out(path);
  out << "{\n  \"generated_from\": \"firmware_lib wtim/params.h kParamInfo\",\n  \"params\": [\n";
  for (int i = 0; i < wtim::kNumParams; ++i) {
    const wtim::ParamInfo& info = wtim::kParamInfo[static_cast<std::size_t>(i)];
    std::string unit;
    si_unit(info, &unit);
    out << "    {\"id\": " << static_cast<int>(info.id) << ", \"name\": \"" << id_name(info) << "\", \"path\": \""
        << info.path << "\", \"si_unit\": \"" << unit << "\"}" << (i + 1 < wtim::kNumParams ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
  return static_cast<bool>(out);
}

/// Every row converts to SI, and no two rows share a name: checked here so
/// that a bad table row fails the build, not a reader of the log.
bool table_is_generatable() {
  std::set<std::string> names;
  for (const wtim::ParamInfo& info : wtim::kParamInfo) {
    std::string unit;
    if (!si_unit(info, &unit)) {
      std::cerr << "gen_param_ids: " << info.path << ": unit '" << info.unit << "' with factor " << info.config_to_si
                << " has no SI unit here; add it to si_unit()\n";
      return false;
    }
    if (!names.insert(id_name(info)).second) {
      std::cerr << "gen_param_ids: " << info.path << ": id name " << id_name(info) << " is taken\n";
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: gen_param_ids <param_ids.hpp> <param_ids.json>\n";
    return 2;
  }
  if (!table_is_generatable()) return 1;
  if (!write_header(argv[1]) || !write_json(argv[2])) {
    std::cerr << "gen_param_ids: cannot write " << argv[1] << " or " << argv[2] << "\n";
    return 1;
  }
  return 0;
}
