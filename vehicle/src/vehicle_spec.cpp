#include "wtim/vehicle/vehicle_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "wtim/config/config_reader.h"

namespace wtim::vehicle {

namespace {

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  const double f = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + f * (y[i] - y[i - 1]);
}

/// One table of the spec ("vehicle", "hil", "terrain.patch[0]"), read
/// through the project's one TOML reader, ConfigReader, so that every error
/// names the file, the dotted key and the value in the same words.  A view
/// that prefixes keys, nothing more.
class Section {
 public:
  Section(const ConfigReader& r, std::string table) : r_(r), prefix_(std::move(table) + ".") {}

  std::string key(const std::string& k) const { return prefix_ + k; }
  [[noreturn]] void fail(const std::string& k, const std::string& why) const { r_.fail(key(k), why); }
  bool has(const std::string& k) const { return r_.has(key(k)); }
  double number(const std::string& k) const { return r_.number(key(k)); }
  double number_or(const std::string& k, double fallback) const { return r_.number_or(key(k), fallback); }
  bool boolean_or(const std::string& k, bool fallback) const { return r_.boolean_or(key(k), fallback); }
  std::string string(const std::string& k) const { return r_.required_string(key(k)); }
  std::string string_or(const std::string& k, const std::string& fallback) const {
    return r_.optional_string(key(k)).value_or(fallback);
  }
  std::vector<double> numbers(const std::string& k, std::size_t min_size) const {
    const std::optional<std::vector<double>> v = r_.optional_number_list(key(k));
    if (!v) fail(k, "is required but missing");
    if (v->size() < min_size) fail(k, "needs at least " + std::to_string(min_size) + " numbers");
    return *v;
  }
  std::vector<double> numbers_or(const std::string& k, std::vector<double> fallback) const {
    return has(k) ? numbers(k, 1) : fallback;
  }

 private:
  const ConfigReader& r_;
  std::string prefix_;
};

/// The spec's tables; each but [hil] is required.
const char* const kTables[] = {"vehicle", "drive", "terrain", "start", "sim", "hil"};

Section section(const ConfigReader& r, const std::string& name) {
  if (!r.has(name)) throw ConfigError(r.source() + ": table [" + name + "] is missing");
  return Section(r, name);
}

void check_increasing(const std::vector<double>& x, const Section& t, const std::string& key) {
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) t.fail(key, "must be strictly increasing");
  }
}

/// A value that must be > 0 (or >= 0 when `zero_ok`), else the key and value are named.
constexpr double kRequired = -1.0;

/// `fallback` == kRequired: the key must be given.
double positive(const Section& t, const std::string& key, double fallback, bool zero_ok = false) {
  const double v = fallback == kRequired ? t.number(key) : t.number_or(key, fallback);
  if (!(zero_ok ? v >= 0.0 : v > 0.0) || !std::isfinite(v)) {
    t.fail(key, "= " + std::to_string(v) + " must be " + (zero_ok ? ">= 0" : "> 0"));
  }
  return v;
}

HilSpec read_hil(const ConfigReader& r, std::size_t num_wheels) {
  const Section t = section(r, "hil");
  HilSpec h;
  h.enabled = true;
  for (double id : t.numbers("node_ids", 1)) {
    if (!(id >= 0 && id <= 63 && id == std::floor(id))) t.fail("node_ids", "entry " + std::to_string(id) + " is not an ODrive node id 0..63");
    h.node_ids.push_back(static_cast<int>(id));
  }
  if (h.node_ids.size() != num_wheels) {
    t.fail("node_ids", "has " + std::to_string(h.node_ids.size()) + " entries for " + std::to_string(num_wheels) + " wheels");
  }
  h.torque_constant_Nm_per_A = positive(t, "torque_constant_Nm_per_A", kRequired);
  h.gear_ratio = positive(t, "gear_ratio", kRequired);
  h.efficiency = positive(t, "efficiency", kRequired);
  if (h.efficiency > 1.0) t.fail("efficiency", "= " + std::to_string(h.efficiency) + " must be in (0, 1]");
  h.encoder_hz = positive(t, "encoder_hz", h.encoder_hz);
  h.iq_hz = positive(t, "iq_hz", h.iq_hz);
  h.heartbeat_hz = positive(t, "heartbeat_hz", h.heartbeat_hz);
  h.inputs_hz = positive(t, "inputs_hz", h.inputs_hz);
  h.epoch_s = positive(t, "epoch_s", h.epoch_s);
  h.load_sensor = t.boolean_or("load_sensor", h.load_sensor);
  h.sinkage_sensor = t.boolean_or("sinkage_sensor", h.sinkage_sensor);
  h.body_rate_sensor = t.boolean_or("body_rate_sensor", h.body_rate_sensor);
  h.velocity_noise_rev_s = positive(t, "velocity_noise_rev_s", 0.0, true);
  h.current_noise_A = positive(t, "current_noise_A", 0.0, true);
  h.ground_speed_noise_m_s = positive(t, "ground_speed_noise_m_s", 0.0, true);
  h.load_noise_N = positive(t, "load_noise_N", 0.0, true);
  h.sinkage_noise_m = positive(t, "sinkage_noise_m", 0.0, true);
  h.gyro_noise_rad_s = positive(t, "gyro_noise_rad_s", 0.0, true);
  const double seed = positive(t, "seed", 1.0, true);
  if (seed != std::floor(seed) || seed > 9.0e15) t.fail("seed", "= " + std::to_string(seed) + " must be a whole number");
  h.seed = static_cast<std::uint64_t>(seed);
  h.interface = t.string_or("interface", h.interface);
  // candump -L writes "name" between spaces, at most IFNAMSIZ - 1 characters.
  if (h.interface.empty() || h.interface.size() > 15 || h.interface.find_first_of(" \t") != std::string::npos) {
    t.fail("interface", "= '" + h.interface + "' must be 1 to 15 characters without spaces");
  }
  return h;
}

}  // namespace

double DriveProfile::left_at(double t_s) const { return interpolate(time_s, left_rad_s, t_s); }
double DriveProfile::right_at(double t_s) const { return interpolate(time_s, right_rad_s, t_s); }
double DriveProfile::split_at(double t_s) const {
  return split_rad_s.empty() ? 0.0 : interpolate(time_s, split_rad_s, t_s);
}
double TerrainProfile::slope_deg_at(double x_m) const { return interpolate(slope_x_m, slope_deg, x_m); }

namespace {

/// A path in a spec, relative to the spec's folder.
std::string resolve_against(const std::filesystem::path& dir, const std::string& p) {
  const std::filesystem::path f(p);
  return (f.is_absolute() ? f : dir / f).lexically_normal().string();
}

/// [vehicle]: the chassis, the wheels (two per axle) and the motors.
void read_vehicle(const ConfigReader& r, const std::filesystem::path& dir, VehicleSpec* spec) {
  VehicleSpec& s = *spec;
  const auto resolve = [&dir](const std::string& p) { return resolve_against(dir, p); };
  const Section v = section(r, "vehicle");
  s.name = v.string("name");
  s.soil_file = resolve(v.string("soil"));
  s.chassis_mass_kg = v.number("chassis_mass");
  const std::vector<double> size = v.numbers("chassis_size", 3);
  s.chassis_size_m = Eigen::Vector3d(size[0], size[1], size[2]);
  s.wheel_mass_kg = v.number("wheel_mass");
  s.wheel_armature_kg_m2 = v.number_or("wheel_armature", 0.0);
  const std::vector<double> axles = v.numbers("axle_x", 1);
  const double track = v.number("track");
  const double wheel_z = v.number("wheel_z");
  for (std::size_t i = 0; i < axles.size(); ++i) {
    for (int side : {+1, -1}) {
      WheelMount w;
      w.name = std::string(side > 0 ? "l" : "r") + std::to_string(i + 1);
      w.position_m = Eigen::Vector3d(axles[i], side * track / 2, wheel_z);
      w.side = side;
      w.split_share = axles.size() > 1 ? 1.0 - 2.0 * static_cast<double>(i) / static_cast<double>(axles.size() - 1)
                                       : 0.0;
      s.wheels.push_back(w);
    }
  }
  s.motor_gain_N_m_s = v.number("motor_gain");
  s.motor_torque_limit_Nm = v.number("motor_torque_limit");
  if (!(s.chassis_mass_kg > 0 && s.wheel_mass_kg > 0 && track > 0 && s.motor_gain_N_m_s > 0 &&
        s.motor_torque_limit_Nm > 0 && size[0] > 0 && size[1] > 0 && size[2] > 0)) {
    v.fail("chassis_mass", "and the other masses, sizes, track, motor_gain and motor_torque_limit must be > 0");
  }
}

/// [drive]: the wheel-speed commands over time.
void read_drive(const ConfigReader& r, VehicleSpec* spec) {
  VehicleSpec& s = *spec;
  const Section d = section(r, "drive");
  s.drive.time_s = d.numbers("time_s", 1);
  s.drive.left_rad_s = d.numbers("left_rad_s", 1);
  s.drive.right_rad_s = d.numbers("right_rad_s", 1);
  s.drive.split_rad_s = d.numbers_or("split_rad_s", {});
  if (!s.drive.split_rad_s.empty() && s.drive.split_rad_s.size() != s.drive.time_s.size()) {
    d.fail("split_rad_s", "must have as many entries as time_s");
  }
  if (s.drive.left_rad_s.size() != s.drive.time_s.size() || s.drive.right_rad_s.size() != s.drive.time_s.size()) {
    d.fail("left_rad_s", "and right_rad_s must have as many entries as time_s");
  }
  check_increasing(s.drive.time_s, d, "time_s");
}

/// [terrain]: the heightfield's extent, its slope profile and soil patches.
void read_terrain(const ConfigReader& r, const std::filesystem::path& dir, VehicleSpec* spec) {
  VehicleSpec& s = *spec;
  const auto resolve = [&dir](const std::string& p) { return resolve_against(dir, p); };
  const Section t = section(r, "terrain");
  const std::vector<double> xr = t.numbers("x_range", 2), yr = t.numbers("y_range", 2);
  s.terrain.x_min_m = xr[0];
  s.terrain.x_max_m = xr[1];
  s.terrain.y_min_m = yr[0];
  s.terrain.y_max_m = yr[1];
  s.terrain.spacing_m = t.number("spacing");
  s.terrain.slope_x_m = t.numbers_or("slope_x", {0.0});
  s.terrain.slope_deg = t.numbers_or("slope_deg", {0.0});
  if (s.terrain.slope_x_m.size() != s.terrain.slope_deg.size()) t.fail("slope_deg", "must match slope_x");
  check_increasing(s.terrain.slope_x_m, t, "slope_x");
  for (double a : s.terrain.slope_deg) {
    if (!(std::abs(a) < 60.0)) t.fail("slope_deg", "must be in (-60, 60)");
  }
  if (!(xr[1] > xr[0] && yr[1] > yr[0] && s.terrain.spacing_m > 0)) t.fail("x_range", "and y_range must be increasing");
  const std::size_t patches = r.array_of_tables_size(t.key("patch"));
  for (std::size_t i = 0; i < patches; ++i) {
    const Section p(r, ConfigReader::element(t.key("patch"), i));
    const std::vector<double> px = p.numbers("x_range", 2), py = p.numbers("y_range", 2);
    s.soil_patches.push_back(SoilPatch{resolve(p.string("soil")), px[0], px[1], py[0], py[1]});
  }
}

/// [start]: the initial pose.
void read_start(const ConfigReader& r, VehicleSpec* spec) {
  VehicleSpec& s = *spec;
  const Section st = section(r, "start");
  s.start_x_m = st.number("x");
  s.start_y_m = st.number("y");
  s.start_yaw_deg = st.number("yaw_deg");
}

/// [sim]: the time step and the contact damping.
void read_sim(const ConfigReader& r, VehicleSpec* spec) {
  VehicleSpec& s = *spec;
  const Section sim = section(r, "sim");
  s.timestep_s = sim.number("timestep");
  s.damping_ratio = sim.number("damping_ratio");
  s.standstill_speed_m_s = sim.number_or("standstill_speed", s.standstill_speed_m_s);
  if (!(s.timestep_s > 0 && s.damping_ratio >= 0 && s.standstill_speed_m_s > 0)) {
    sim.fail("timestep", "and standstill_speed must be > 0, damping_ratio >= 0");
  }
}

/// Only the spec's tables are allowed at the top level: a misspelt table
/// name is named as such, before its keys would be named one by one.
void reject_unknown_tables(const ConfigReader& r) {
  for (const std::string& key : r.table_keys("")) {
    if (std::find(std::begin(kTables), std::end(kTables), key) == std::end(kTables)) {
      throw ConfigError(r.source() + ": unknown table [" + key + "]");
    }
  }
}

}  // namespace

VehicleSpec load_vehicle_spec(const std::string& path) {
  const ConfigReader r = ConfigReader::from_file(path);
  reject_unknown_tables(r);
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  VehicleSpec s;
  read_vehicle(r, dir, &s);
  read_drive(r, &s);
  read_terrain(r, dir, &s);
  read_start(r, &s);
  read_sim(r, &s);
  if (r.has("hil")) s.hil = read_hil(r, s.wheels.size());
  r.reject_unknown();
  return s;
}

}  // namespace wtim::vehicle
