#include "wtim/node/node_config.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "wtim/estimator/estimator_config.h"
#include "wtim/estimator/feed_forward_table.h"
#include "wtim/estimator/soil_library.h"

namespace wtim::node {

namespace {

[[noreturn]] void fail(const ConfigReader& r, const std::string& key, const std::string& reason) {
  throw ConfigError(r.source() + ": key '" + key + "' " + reason);
}

constexpr double kMaxReceiveBuffer_bytes = 1 << 30;

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

double positive(const ConfigReader& r, const std::string& key, double fallback) {
  const double v = r.number_or(key, fallback);
  if (!(v > 0.0)) fail(r, key, "must be > 0, got " + format_number(v));
  return v;
}

double non_negative(const ConfigReader& r, const std::string& key, double fallback) {
  const double v = r.number_or(key, fallback);
  if (!(v >= 0.0)) fail(r, key, "must be >= 0, got " + format_number(v));
  return v;
}

}  // namespace

drivers::CanSocketOptions socket_options(const CanSettings& can) {
  drivers::CanSocketOptions o;
  o.interface_name = can.interface;
  o.receive_buffer_bytes = can.receive_buffer_bytes;
  return o;
}

namespace {

void read_can(const ConfigReader& r, CanSettings* can) {
  can->interface = r.optional_string("can.interface").value_or(can->interface);
  if (can->interface.empty()) fail(r, "can.interface", "must name a CAN interface, got \"\"");
  const std::string protocol = r.choice_or("can.protocol", {"odrive", "cia402"}, "odrive");
  can->protocol = protocol == "odrive" ? Protocol::kOdrive : Protocol::kCia402;
  can->request_iq_hz = non_negative(r, "can.request_iq_hz", can->request_iq_hz);
  can->expected_frame_rate_hz = non_negative(r, "can.expected_frame_rate_hz", can->expected_frame_rate_hz);
  const double rcvbuf = non_negative(r, "can.receive_buffer_bytes", can->receive_buffer_bytes);
  if (rcvbuf > kMaxReceiveBuffer_bytes || rcvbuf != std::floor(rcvbuf)) {
    fail(r, "can.receive_buffer_bytes", "must be a whole number of bytes <= 2^30, got " + format_number(rcvbuf));
  }
  can->receive_buffer_bytes = static_cast<int>(rcvbuf);
  if (can->protocol != Protocol::kCia402) return;
  drivers::cia402::Scaling s;
  s.rated_current_A = positive(r, "cia402.rated_current_A", 0.0);
  s.rated_torque_Nm = positive(r, "cia402.rated_torque_Nm", 0.0);
  s.velocity_rad_s_per_unit = positive(r, "cia402.velocity_rad_s_per_unit", 0.0);
  s.position_rad_per_unit = positive(r, "cia402.position_rad_per_unit", 0.0);
  can->cia402 = drivers::cia402::default_config(s);
}

/// One entry per wheel; `count` is 0 until the first list fixes it.
std::vector<double> wheel_list(const ConfigReader& r, const std::string& key, std::size_t* count, bool required) {
  const std::optional<std::vector<double>> v = r.optional_number_list(key);
  if (!v) {
    if (required) fail(r, key, "is required: one value per wheel");
    return {};
  }
  if (v->empty() || v->size() > drivers::kMaxWheels) {
    fail(r, key, "must list 1.." + std::to_string(drivers::kMaxWheels) + " wheels, got " + std::to_string(v->size()));
  }
  if (*count != 0 && v->size() != *count) {
    fail(r, key, "must have one entry per wheel (" + std::to_string(*count) + "), got " + std::to_string(v->size()));
  }
  *count = v->size();
  return *v;
}

/// The hardware keys of a drivetrain table, its sensors' noise included.
constexpr const char* kDrivetrainHardwareKeys[] = {"torque_constant_Nm_per_A", "gear_ratio", "efficiency",
                                                   "omega_std_rad_s", "current_std_A"};

/// A drivetrain table's sensor noise (issue 16): optional, each > 0.
WheelSensorNoise read_sensor_noise(const ConfigReader& r, const std::string& table) {
  WheelSensorNoise n;
  for (const auto& [key, field] : {std::pair{".omega_std_rad_s", &n.omega_std_rad_s}, std::pair{".current_std_A", &n.current_std_A}}) {
    if (r.has(table + key)) *field = positive(r, table + key, 0.0);
  }
  return n;
}

drivers::DrivetrainConfig read_drivetrain(const ConfigReader& r, const std::string& table) {
  drivers::DrivetrainConfig d;
  d.torque_constant_Nm_per_A = positive(r, table + ".torque_constant_Nm_per_A", 0.0);
  d.gear_ratio = positive(r, table + ".gear_ratio", d.gear_ratio);
  d.efficiency = r.number_or(table + ".efficiency", d.efficiency);
  if (!(d.efficiency > 0.0 && d.efficiency <= 1.0)) {
    fail(r, table + ".efficiency", "must be in (0, 1], got " + format_number(d.efficiency));
  }
  return d;
}

/// Each wheel's drivetrain: the [drivetrains.<name>] table its entry of
/// wheels.drivetrain names, or, without that list, the one [drivetrain].
/// `tables` gets each wheel's table name, for the keys read after it.
std::vector<drivers::DrivetrainConfig> read_wheel_drivetrains(const ConfigReader& r, std::size_t n,
                                                              std::vector<std::string>* tables) {
  if (!r.has("wheels.drivetrain")) {
    for (const std::string& key : r.table_keys("drivetrains")) {
      fail(r, "drivetrains." + key, "is named by no wheel: list one name per wheel in wheels.drivetrain");
    }
    tables->assign(n, "drivetrain");
    return std::vector<drivers::DrivetrainConfig>(n, read_drivetrain(r, "drivetrain"));
  }
  for (const char* key : kDrivetrainHardwareKeys) {
    if (r.has(std::string("drivetrain.") + key)) {
      fail(r, std::string("drivetrain.") + key,
           "is unused: every wheel names a [drivetrains.*] table in wheels.drivetrain (keep only torque_source and "
           "max_pair_skew_s in [drivetrain])");
    }
  }
  const std::vector<std::string> names = r.string_list("wheels.drivetrain");
  if (names.size() != n) {
    fail(r, "wheels.drivetrain", "must have one entry per wheel (" + std::to_string(n) + "), got " +
                                     std::to_string(names.size()));
  }
  std::vector<drivers::DrivetrainConfig> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (r.table_keys("drivetrains." + names[i]).empty()) {
      fail(r, "wheels.drivetrain", "entry " + std::to_string(i) + " names [drivetrains." + names[i] +
                                       "], which is not in this config");
    }
    out.push_back(read_drivetrain(r, "drivetrains." + names[i]));
    tables->push_back("drivetrains." + names[i]);
  }
  for (const std::string& key : r.table_keys("drivetrains")) {
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      fail(r, "drivetrains." + key, "is named by no wheel in wheels.drivetrain");
    }
  }
  return out;
}

/// The node config's key for a field of the drivers' wheel table (which
/// names it "wheels.node_id", "wheels.gear_ratio"...): prefixing it once more
/// gave "wheels.wheels.node_id", a key no config has.
std::string config_key_of(const std::string& driver_field) {
  const std::string name = driver_field.substr(driver_field.find('.') + 1);
  if (name == "node_id" || name == "index") return "wheels.node_ids";
  if (name == "direction") return "wheels.direction";
  return "drivetrain." + name;
}

/// The node ids the bus protocol can address: CAN Simple (ODrive) 0..63,
/// CiA 402 (CANopen) 1..127.
void check_node_id(const ConfigReader& r, Protocol protocol, std::size_t i, double id) {
  const double lo = protocol == Protocol::kOdrive ? 0.0 : 1.0;
  const double hi = protocol == Protocol::kOdrive ? 63.0 : 127.0;
  if (id < lo || id > hi || id != std::floor(id)) {
    fail(r, "wheels.node_ids",
         "entry " + std::to_string(i) + " must be a " + (protocol == Protocol::kOdrive ? "CAN Simple (ODrive)" : "CANopen") +
             " node id " + format_number(lo) + ".." + format_number(hi) + ", got " + format_number(id));
  }
}

void read_wheels(const ConfigReader& r, NodeConfig* c) {
  std::size_t n = 0;
  const std::vector<double> ids = wheel_list(r, "wheels.node_ids", &n, true);
  const std::vector<double> loads = wheel_list(r, "wheels.static_load_N", &n, true);
  const std::vector<double> xs = wheel_list(r, "wheels.position_x_m", &n, false);
  const std::vector<double> ys = wheel_list(r, "wheels.position_y_m", &n, false);
  const std::vector<double> directions = wheel_list(r, "wheels.direction", &n, false);
  std::vector<std::string> tables;
  const std::vector<drivers::DrivetrainConfig> drivetrains = read_wheel_drivetrains(r, n, &tables);
  c->wheels.num_wheels = n;
  c->wheels.torque_source = r.choice_or("drivetrain.torque_source", {"current", "drive_estimate"}, "current") ==
                                    "current"
                                ? drivers::TorqueSource::kFromCurrent
                                : drivers::TorqueSource::kFromDriveEstimate;
  for (std::size_t i = 0; i < n; ++i) {
    c->sensor_noise[i] = read_sensor_noise(r, tables[i]);
    if (c->sensor_noise[i].current_std_A > 0.0 && c->wheels.torque_source != drivers::TorqueSource::kFromCurrent) {
      fail(r, tables[i] + ".current_std_A",
           "needs drivetrain.torque_source = \"current\": the drive's own torque estimate is not K_t times a "
           "measured current (state its noise as [noise] torque_std_Nm)");
    }
  }
  c->wheels.max_pair_skew_s = positive(r, "drivetrain.max_pair_skew_s", c->wheels.max_pair_skew_s);
  for (std::size_t i = 0; i < n; ++i) {
    check_node_id(r, c->can.protocol, i, ids[i]);
    if (!(loads[i] > 0.0)) {
      fail(r, "wheels.static_load_N", "entry " + std::to_string(i) + " must be > 0, got " + format_number(loads[i]));
    }
    const double direction = directions.empty() ? 1.0 : directions[i];
    if (direction != 1.0 && direction != -1.0) {
      fail(r, "wheels.direction", "entry " + std::to_string(i) + " must be 1 or -1, got " + format_number(direction));
    }
    c->wheels.wheels[i] = {static_cast<std::uint8_t>(ids[i]), static_cast<std::uint8_t>(i), drivetrains[i],
                           static_cast<std::int8_t>(direction)};
    c->static_load_N[i] = loads[i];
    c->placement[i] = {xs.empty() ? 0.0 : xs[i], ys.empty() ? 0.0 : ys[i]};
  }
  drivers::WheelConfigError e;
  if (!drivers::validate(c->wheels, e)) fail(r, config_key_of(e.field), std::string(e.reason) + ", got " + format_number(e.value));
}

int whole_in(const ConfigReader& r, const std::string& key, int fallback, int lo, int hi) {
  const std::optional<std::int64_t> v = r.optional_integer(key);
  if (!v) return fallback;
  if (*v < lo || *v > hi) {
    fail(r, key, "must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     std::to_string(*v));
  }
  return static_cast<int>(*v);
}

void read_feed_forward_table(const ConfigReader& r, FeedForwardSettings* ff) {
  ff->table_loads = whole_in(r, "node.ff_table_loads", ff->table_loads, 2, estimator::FeedForwardTable::kMaxLoads);
  ff->table_slips = whole_in(r, "node.ff_table_slips", ff->table_slips, 2, estimator::FeedForwardTable::kMaxSlips);
  if (const auto range = r.optional_numbers<2>("node.ff_load_range_N")) {
    if (!((*range)[0] > 0.0 && (*range)[1] > (*range)[0])) {
      fail(r, "node.ff_load_range_N", "must be [low, high] with 0 < low < high, got [" + format_number((*range)[0]) +
                                          ", " + format_number((*range)[1]) + "]");
    }
    ff->load_min_N = (*range)[0];
    ff->load_max_N = (*range)[1];
  }
}

void read_real_time(const ConfigReader& r, RealTimeSettings* rt) {
  rt->lock_memory = r.boolean_or("node.mlockall", rt->lock_memory);
  rt->fifo_priority = whole_in(r, "node.rt_priority", rt->fifo_priority, 0, 99);
  rt->estimation_nice = whole_in(r, "node.estimation_nice", rt->estimation_nice, 0, 19);
  if (const auto cpus = r.optional_number_list("node.cpu_affinity")) {
    for (double cpu : *cpus) {
      if (!(cpu >= 0.0 && cpu < 1024.0 && cpu == std::floor(cpu))) {
        fail(r, "node.cpu_affinity", "must list CPU numbers 0..1023, got " + format_number(cpu));
      }
      rt->cpus.push_back(static_cast<int>(cpu));
    }
  }
}

void read_node_table(const ConfigReader& r, NodeConfig* c) {
  c->lcm_url = r.optional_string("node.lcm_url").value_or("");
  c->channels = read_channel_names(r);
  c->sample_rate_hz = non_negative(r, "node.sample_rate_hz", c->sample_rate_hz);
  c->rates.soil_estimate_hz = positive(r, "node.soil_estimate_hz", c->rates.soil_estimate_hz);
  c->rates.traction_ff_hz = non_negative(r, "node.traction_ff_hz", c->rates.traction_ff_hz);
  if (c->rates.traction_ff_hz > kMaxTractionFfHz) {
    fail(r, "node.traction_ff_hz", "must be <= 1000 (0: on every CAN sample), got " +
                                       format_number(c->rates.traction_ff_hz));
  }
  c->rates.health_hz = positive(r, "node.health_hz", c->rates.health_hz);
  c->timeouts.wheel_stale_s = positive(r, "node.wheel_stale_s", c->timeouts.wheel_stale_s);
  c->timeouts.input_stale_s = positive(r, "node.input_stale_s", c->timeouts.input_stale_s);
  c->timeouts.align_tolerance_s = positive(r, "node.align_tolerance_s", c->timeouts.align_tolerance_s);
  c->timeouts.align_wait_s = positive(r, "node.align_wait_s", c->timeouts.align_wait_s);
  FeedForwardSettings& ff = c->feed_forward;
  ff.target_slip = r.number_or("node.target_slip", ff.target_slip);
  ff.slip_from = r.number_or("node.ff_slip_from", ff.slip_from);
  ff.slip_to = r.number_or("node.ff_slip_to", ff.slip_to);
  if (!(ff.slip_from > -1.0 && ff.slip_from < ff.slip_to && ff.slip_to < 1.0)) {
    fail(r, "node.ff_slip_to", "must satisfy -1 < ff_slip_from < ff_slip_to < 1, got " + format_number(ff.slip_from) +
                                   " .. " + format_number(ff.slip_to));
  }
  if (!(ff.target_slip > -1.0 && ff.target_slip < 1.0)) {
    fail(r, "node.target_slip", "must lie in (-1, 1), got " + format_number(ff.target_slip));
  }
  read_feed_forward_table(r, &ff);
  read_real_time(r, &c->real_time);
}

void read_estimator(const ConfigReader& r, NodeConfig* c) {
  const std::string free_list = r.optional_string("node.free").value_or(estimator::kDefaultFreeList);
  try {
    c->free = estimator::FreeParameters::parse(free_list);
  } catch (const std::invalid_argument& e) {
    fail(r, "node.free", std::string("= \"") + free_list + "\": " + e.what());
  }
  c->soil_library_path = estimator::read_library_path(r);
  std::optional<estimator::SoilLibrary> library;
  if (estimator::read_prior_class(r)) library = estimator::SoilLibrary::load(c->soil_library_path);
  c->prior = estimator::read_prior(r, c->free, c->model.params, library ? &*library : nullptr);
  c->noise = estimator::read_noise_config(r);
  c->online = estimator::read_online_settings(r);
}

}  // namespace

std::string resolve_path(const std::string& base_dir, const std::string& path) {
  if (path.empty() || path.front() == '/' || base_dir.empty()) return path;
  return base_dir + "/" + path;
}

NodeConfig read_node_config(const ConfigReader& r, const std::string& base_dir) {
  NodeConfig c;
  c.source = r.source();
  c.base_dir = base_dir;
  c.model = read_model_config(r);
  read_estimator(r, &c);
  read_node_table(r, &c);
  read_can(r, &c.can);  // before the wheels: the protocol decides the node id range
  read_wheels(r, &c);
  r.delegate("sim");  // --sim's own table, read by wtim::sim (sim_settings.h): the node knows no plant
  r.reject_unknown();
  return c;
}

NodeConfig load_node_config(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return read_node_config(ConfigReader::from_file(path), dir);
}

void describe(const NodeConfig& c, std::ostream& out) {
  out << c.source << ": ok. CAN interface " << c.can.interface << " ("
      << (c.can.protocol == Protocol::kOdrive ? "ODrive CAN Simple" : "CANopen CiA 402")
      << ", not looked up), " << c.wheels.num_wheels << " wheels, free";
  for (int i = 0; i < c.free.size(); ++i) out << (i == 0 ? " " : ", ") << c.free.path(i);
  out << "\n";
  for (std::size_t i = 0; i < c.wheels.num_wheels; ++i) {
    const drivers::WheelChannel& w = c.wheels.wheels[i];
    out << "  wheel " << i << ": node id " << static_cast<int>(w.node_id) << ", direction "
        << (w.direction > 0 ? "+1" : "-1 (mirrored)") << ", K_t " << w.drivetrain.torque_constant_Nm_per_A
        << " N.m/A, gear ratio " << w.drivetrain.gear_ratio << ", efficiency " << w.drivetrain.efficiency
        << ", static load " << c.static_load_N[i] << " N";
    const WheelSensorNoise& n = c.sensor_noise[i];
    if (n.omega_std_rad_s > 0.0) out << ", encoder sigma " << n.omega_std_rad_s << " rad/s";
    if (n.current_std_A > 0.0) out << ", current sigma " << n.current_std_A << " A";
    out << "\n";
  }
}

std::string default_sim_config_path() {
  for (const char* p : {WTIM_NODE_SOURCE_CONFIG, WTIM_NODE_INSTALL_CONFIG}) {
    if (std::ifstream(p).good()) return p;
  }
  return WTIM_NODE_INSTALL_CONFIG;
}

}  // namespace wtim::node
