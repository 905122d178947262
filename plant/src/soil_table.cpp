#include "soil_table.h"

#include <cstring>
#include <sstream>

#include "wtim/validate.h"

namespace wtim::plant::detail {

namespace {

constexpr const char* kSoilPrefix = "soil.";
constexpr std::size_t kSoilPrefixLength = 5;

bool is_soil_path(const char* path) { return std::strncmp(path, kSoilPrefix, kSoilPrefixLength) == 0; }
bool is_soil(const ParamInfo& info) { return is_soil_path(info.path); }

std::string leaf_of(const ParamInfo& info) { return std::string(info.path + kSoilPrefixLength); }

void reject_unknown_soil_keys(const ConfigReader& reader, const std::string& table) {
  for (const std::string& key : reader.table_keys(table)) {
    bool known = false;
    std::string names;
    for (const ParamInfo& info : kCoreParamInfo) {
      if (!is_soil(info)) continue;
      known = known || key == leaf_of(info);
      names += (names.empty() ? "" : ", ") + leaf_of(info);
    }
    if (!known) {
      throw ConfigError(reader.source() + ": key '" + table + "." + key + "' is not a soil parameter (known: " + names +
                        ")");
    }
  }
}

}  // namespace

ModelConfig with_soil_table(const ModelConfig& model, const ConfigReader& reader, const std::string& table) {
  if (!reader.has(table)) throw ConfigError(reader.source() + ": table '" + table + "' is required but missing");
  reject_unknown_soil_keys(reader, table);
  ModelConfig out = model;
  for (const ParamInfo& info : kCoreParamInfo) {
    if (is_soil(info)) out.params[info.id] = reader.number_or(table + "." + leaf_of(info), 0.0) * info.config_to_si;
  }
  // As read_model_config: the anisotropic Wong moduli default to the isotropic one.
  const double k_w = out.params[Param::kPeakShearDisplacement];
  for (const Param id : {Param::kPeakShearDisplacementTangential, Param::kPeakShearDisplacementLateral}) {
    if (out.params[id] == 0.0) out.params[id] = k_w;
  }
  const Status st = validate_params(out.params, out.options);
  if (!st.ok()) {
    std::ostringstream os;
    const std::string key =
        is_soil_path(st.field) ? table + "." + (st.field + kSoilPrefixLength) : std::string(st.field);
    os << reader.source() << ": key '" << key << "' = " << st.value << " " << st.reason;
    throw ConfigError(os.str());
  }
  return out;
}

}  // namespace wtim::plant::detail
