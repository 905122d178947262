// Reading the [plant] table.  Range checks live in validate() (one place for
// configs read here and configs the node builds in code); this file checks
// types and turns validate()'s field names into the config's keys.
#include "wtim/plant/plant_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "soil_table.h"
#include "wtim/validate.h"

namespace wtim::plant {

namespace {

constexpr double kMaxSeed = 9007199254740992.0;  // 2^53: larger integers are not exact in a TOML float

[[noreturn]] void fail(const ConfigReader& r, const std::string& key, double value, const std::string& reason) {
  std::ostringstream os;
  os << r.source() << ": key '" << key << "' = " << value << " " << reason;
  throw ConfigError(os.str());
}

/// A whole number in [lo, hi]; required when there is no fallback.
double whole_number(const ConfigReader& r, const std::string& key, double lo, double hi,
                    std::optional<double> fallback = std::nullopt) {
  const double v = fallback ? r.number_or(key, *fallback) : r.number(key);
  if (!(v == std::floor(v) && v >= lo && v <= hi)) {
    std::ostringstream range;
    range << "must be a whole number in [" << lo << ", " << hi << "]";
    fail(r, key, v, range.str());
  }
  return v;
}

PlantWheel read_wheel(const ConfigReader& r, const std::string& table) {
  PlantWheel w;
  w.node_id = static_cast<std::uint8_t>(whole_number(r, table + ".node_id", 0, drivers::odrive::kMaxNodeId));
  w.wheel_index = static_cast<std::uint8_t>(whole_number(r, table + ".index", 0, kMaxPlantWheels - 1));
  w.load_N = r.number(table + ".load_N");
  w.sweep_phase = r.number_or(table + ".sweep_phase", 0.0);
  w.drivetrain.torque_constant_Nm_per_A = r.number(table + ".torque_constant_Nm_per_A");
  w.drivetrain.gear_ratio = r.number_or(table + ".gear_ratio", 1.0);
  w.drivetrain.efficiency = r.number_or(table + ".efficiency", 1.0);
  const double direction = r.number_or(table + ".direction", 1.0);
  if (direction != 1.0 && direction != -1.0) fail(r, table + ".direction", direction, "must be 1 or -1");
  w.direction = static_cast<std::int8_t>(direction);
  return w;
}

/// [plant.wheels.<name>], in the robot's wheel order.
std::vector<std::pair<std::string, PlantWheel>> read_wheels(const ConfigReader& r) {
  std::vector<std::pair<std::string, PlantWheel>> wheels;
  for (const std::string& name : r.table_keys("plant.wheels")) {
    wheels.emplace_back(name, read_wheel(r, "plant.wheels." + name));
  }
  std::sort(wheels.begin(), wheels.end(),
            [](const auto& a, const auto& b) { return a.second.wheel_index < b.second.wheel_index; });
  return wheels;
}

/// [plant.effects.<name>]: effects only the truth has, on top of the base's.
void read_truth_effects(const ConfigReader& r, ModelConfig* truth) {
  read_effect_tables(r, "plant.", &truth->params, &truth->options);
  const Status st = validate_params(truth->params, truth->options);
  if (!st.ok()) fail(r, std::string("plant.") + st.field, st.value, st.reason);
}

std::string resolve(const std::string& base_dir, const std::string& path) {
  const std::filesystem::path p(path);
  return p.is_absolute() || base_dir.empty() ? path : (std::filesystem::path(base_dir) / p).string();
}

/// [plant.schedule.<name>]: start_s and either soil_file (that config's
/// [soil]) or an inline [plant.schedule.<name>.soil] table.
TruthPhase read_phase(const ConfigReader& r, const std::string& name, const ModelConfig& truth,
                      const std::string& base_dir) {
  const std::string table = "plant.schedule." + name;
  TruthPhase phase;
  phase.name = name;
  phase.start_s = r.number(table + ".start_s");
  const std::optional<std::string> file = r.optional_string(table + ".soil_file");
  const bool inline_soil = r.has(table + ".soil");
  if (file.has_value() == inline_soil) {
    throw ConfigError(r.source() + ": table '" + table + "' needs exactly one of 'soil_file' and a [" + table +
                      ".soil] table");
  }
  if (file) {
    const ConfigReader soil_reader = ConfigReader::from_file(resolve(base_dir, *file));
    phase.model = detail::with_soil_table(truth, soil_reader, "soil");
  } else {
    phase.model = detail::with_soil_table(truth, r, table + ".soil");
  }
  return phase;
}

std::vector<TruthPhase> read_schedule(const ConfigReader& r, const ModelConfig& truth, const std::string& base_dir) {
  std::vector<TruthPhase> phases;
  for (const std::string& name : r.table_keys("plant.schedule")) phases.push_back(read_phase(r, name, truth, base_dir));
  std::sort(phases.begin(), phases.end(), [](const auto& a, const auto& b) { return a.start_s < b.start_s; });
  if (!phases.empty() && phases.front().start_s > 0.0) phases.insert(phases.begin(), TruthPhase{"base", 0.0, truth});
  return phases;
}

void read_drive(const ConfigReader& r, DriveProfile* d) {
  d->ground_speed_m_s = r.number_or("plant.ground_speed_m_s", d->ground_speed_m_s);
  d->slip_min = r.number_or("plant.sweep.slip_min", d->slip_min);
  d->slip_max = r.number_or("plant.sweep.slip_max", d->slip_max);
  d->sweep_period_s = r.number_or("plant.sweep.period_s", d->sweep_period_s);
  d->slip_angle_rad = r.number_or("plant.sweep.slip_angle_deg", d->slip_angle_rad / kDegToRad) * kDegToRad;
}

void read_rates(const ConfigReader& r, MessageRates* m) {
  m->encoder_hz = r.number_or("plant.rates.encoder_hz", m->encoder_hz);
  m->iq_hz = r.number_or("plant.rates.iq_hz", m->iq_hz);
  m->heartbeat_hz = r.number_or("plant.rates.heartbeat_hz", m->heartbeat_hz);
  m->torques_hz = r.number_or("plant.rates.torques_hz", m->torques_hz);
  m->bus_voltage_hz = r.number_or("plant.rates.bus_voltage_hz", m->bus_voltage_hz);
}

void read_noise(const ConfigReader& r, SensorNoise* n) {
  n->velocity_rev_s = r.number_or("plant.noise.velocity_rev_s", n->velocity_rev_s);
  n->current_A = r.number_or("plant.noise.current_A", n->current_A);
  n->ground_speed_m_s = r.number_or("plant.noise.ground_speed_m_s", n->ground_speed_m_s);
  n->drawbar_N = r.number_or("plant.noise.drawbar_N", n->drawbar_N);
  n->sinkage_m = r.number_or("plant.noise.sinkage_m", n->sinkage_m);
}

/// validate() names a wheel by its position, "plant.wheels[i]"; the config by its table name.
std::string config_key(const std::string& field, const std::vector<std::pair<std::string, PlantWheel>>& wheels) {
  const std::string prefix = "plant.wheels[";
  if (field.compare(0, prefix.size(), prefix) != 0) return field;
  const std::size_t close = field.find(']');
  const std::size_t i = std::stoul(field.substr(prefix.size(), close - prefix.size()));
  return i < wheels.size() ? "plant.wheels." + wheels[i].first + field.substr(close + 1) : field;
}

}  // namespace

PlantConfig read_plant_config(const ConfigReader& r, const std::string& base_dir) {
  if (!r.has("plant")) throw ConfigError(r.source() + ": table 'plant' is required but missing");
  PlantConfig c;
  c.truth = read_model_config(r);
  read_truth_effects(r, &c.truth);
  c.schedule = read_schedule(r, c.truth, base_dir);
  const auto named_wheels = read_wheels(r);
  for (const auto& [name, wheel] : named_wheels) c.wheels.push_back(wheel);
  read_drive(r, &c.drive);
  read_rates(r, &c.rates);
  read_noise(r, &c.noise);
  c.sensors.drawbar = r.boolean_or("plant.sensors.drawbar", c.sensors.drawbar);
  c.sensors.sinkage = r.boolean_or("plant.sensors.sinkage", c.sensors.sinkage);
  c.lifted_time_constant_s = r.number_or("plant.lifted_time_constant_s", c.lifted_time_constant_s);
  c.reboot_idle_s = r.number_or("plant.reboot_idle_s", c.reboot_idle_s);
  c.contact_period_s = r.number_or("plant.contact_period_s", c.contact_period_s);
  c.bus_voltage_V = r.number_or("plant.bus_voltage_V", c.bus_voltage_V);
  c.seed = static_cast<std::uint64_t>(whole_number(r, "plant.seed", 0, kMaxSeed, static_cast<double>(c.seed)));
  PlantError error;
  if (!validate(c, &error)) fail(r, config_key(error.field, named_wheels), error.value, error.reason);
  return c;
}

PlantConfig load_plant_config(const std::string& path) {
  const ConfigReader r = ConfigReader::from_file(path);
  PlantConfig c = read_plant_config(r, std::filesystem::path(path).parent_path().string());
  r.reject_unknown();
  return c;
}

}  // namespace wtim::plant
