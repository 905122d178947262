// validate() and the views of a PlantConfig the plant and the node share.
#include <cmath>
#include <sstream>

#include "wtim/plant/plant_config.h"
#include "wtim/validate.h"

namespace wtim::plant {

namespace {

/// An ODrive's cyclic message period is at least 1 ms.
constexpr double kMaxCyclicRate_Hz = 1000.0;
constexpr double kMaxSlipAngle_deg = 89.0;

bool fail(PlantError* error, std::string field, double value, std::string reason) {
  *error = PlantError{std::move(field), value, std::move(reason)};
  return false;
}

bool finite_at_least(double v, double lo) { return std::isfinite(v) && v >= lo; }
bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }

std::string wheel_field(std::size_t i, const char* key) { return "plant.wheels[" + std::to_string(i) + "]." + key; }

bool check_wheels(const PlantConfig& c, PlantError* e) {
  if (c.wheels.empty() || c.wheels.size() > kMaxPlantWheels) {
    return fail(e, "plant.wheels", static_cast<double>(c.wheels.size()), "must list 1 to 4 wheels");
  }
  for (std::size_t i = 0; i < c.wheels.size(); ++i) {
    const PlantWheel& w = c.wheels[i];
    if (w.node_id > drivers::odrive::kMaxNodeId) return fail(e, wheel_field(i, "node_id"), w.node_id, "must be <= 63");
    if (w.wheel_index >= kMaxPlantWheels) return fail(e, wheel_field(i, "index"), w.wheel_index, "must be < 4");
    if (!finite_positive(w.load_N)) return fail(e, wheel_field(i, "load_N"), w.load_N, "must be > 0");
    if (!(std::isfinite(w.sweep_phase) && w.sweep_phase >= 0.0 && w.sweep_phase < 1.0)) {
      return fail(e, wheel_field(i, "sweep_phase"), w.sweep_phase, "must be in [0, 1), a fraction of the period");
    }
  }
  return true;
}

/// Each wheel's drivetrain by drivers' own check, one wheel at a time, so
/// that the error names the wheel; and no node or index used twice.
bool check_drivetrains(const PlantConfig& c, PlantError* e) {
  for (std::size_t i = 0; i < c.wheels.size(); ++i) {
    const PlantWheel& w = c.wheels[i];
    drivers::WheelConfig one;
    one.num_wheels = 1;
    one.wheels[0] = drivers::WheelChannel{w.node_id, w.wheel_index, w.drivetrain, w.direction};
    drivers::WheelConfigError we;
    if (!drivers::validate(one, we)) {
      const std::string key = std::string(we.field).substr(std::string("wheels.").size());
      return fail(e, wheel_field(i, key.c_str()), we.value, we.reason);
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (c.wheels[j].node_id == w.node_id) return fail(e, wheel_field(i, "node_id"), w.node_id, "used by two wheels");
      if (c.wheels[j].wheel_index == w.wheel_index) {
        return fail(e, wheel_field(i, "index"), w.wheel_index, "used by two wheels");
      }
    }
  }
  return true;
}

bool check_drive(const DriveProfile& d, PlantError* e) {
  if (!finite_positive(d.ground_speed_m_s)) return fail(e, "plant.ground_speed_m_s", d.ground_speed_m_s, "must be > 0");
  if (!(std::isfinite(d.slip_min) && d.slip_min >= -1.0)) {
    return fail(e, "plant.sweep.slip_min", d.slip_min, "must be >= -1");
  }
  if (!(std::isfinite(d.slip_max) && d.slip_max < 1.0 && d.slip_max >= d.slip_min)) {
    return fail(e, "plant.sweep.slip_max", d.slip_max,
                "must be in [slip_min, 1): slip 1 needs an infinite wheel speed");
  }
  if (!finite_positive(d.sweep_period_s)) return fail(e, "plant.sweep.period_s", d.sweep_period_s, "must be > 0");
  if (!(std::isfinite(d.slip_angle_rad) && std::abs(d.slip_angle_rad) <= kMaxSlipAngle_deg * kDegToRad)) {
    return fail(e, "plant.sweep.slip_angle_deg", d.slip_angle_rad / kDegToRad, "must be in [-89, 89]");
  }
  return true;
}

bool check_rates(const MessageRates& m, PlantError* e) {
  const std::pair<const char*, double> rates[] = {{"plant.rates.encoder_hz", m.encoder_hz},
                                                  {"plant.rates.iq_hz", m.iq_hz},
                                                  {"plant.rates.heartbeat_hz", m.heartbeat_hz},
                                                  {"plant.rates.torques_hz", m.torques_hz},
                                                  {"plant.rates.bus_voltage_hz", m.bus_voltage_hz}};
  for (const auto& [key, hz] : rates) {
    if (!(finite_at_least(hz, 0.0) && hz <= kMaxCyclicRate_Hz)) {
      return fail(e, key, hz, "must be in [0, 1000] (0: on request only; an ODrive's period is >= 1 ms)");
    }
  }
  return true;
}

bool check_noise(const SensorNoise& n, PlantError* e) {
  const std::pair<const char*, double> sigmas[] = {{"plant.noise.velocity_rev_s", n.velocity_rev_s},
                                                   {"plant.noise.current_A", n.current_A},
                                                   {"plant.noise.ground_speed_m_s", n.ground_speed_m_s},
                                                   {"plant.noise.drawbar_N", n.drawbar_N},
                                                   {"plant.noise.sinkage_m", n.sinkage_m}};
  for (const auto& [key, sigma] : sigmas) {
    if (!finite_at_least(sigma, 0.0)) return fail(e, key, sigma, "must be >= 0 (a standard deviation)");
  }
  return true;
}

bool check_model(const ModelConfig& m, const std::string& what, PlantError* e) {
  const Status st = validate_params(m.params, m.options);
  return st.ok() || fail(e, what + st.field, st.value, st.reason);
}

bool check_schedule(const PlantConfig& c, PlantError* e) {
  for (std::size_t i = 0; i < c.schedule.size(); ++i) {
    const TruthPhase& p = c.schedule[i];
    const std::string key = "plant.schedule." + p.name;
    if (!finite_at_least(p.start_s, 0.0)) return fail(e, key + ".start_s", p.start_s, "must be >= 0");
    if (i == 0 && p.start_s != 0.0) return fail(e, key + ".start_s", p.start_s, "the first phase must start at 0");
    if (i > 0 && !(p.start_s > c.schedule[i - 1].start_s)) {
      return fail(e, key + ".start_s", p.start_s, "must be later than the phase before it");
    }
    if (p.model.params.radius_m() != c.truth.params.radius_m()) {
      return fail(e, key + ".wheel.radius", p.model.params.radius_m(), "must equal the base wheel's: one wheel");
    }
    if (!check_model(p.model, key + ".", e)) return false;
  }
  return true;
}

bool check_scalars(const PlantConfig& c, PlantError* e) {
  if (!finite_positive(c.lifted_time_constant_s)) {
    return fail(e, "plant.lifted_time_constant_s", c.lifted_time_constant_s, "must be > 0");
  }
  if (!finite_at_least(c.reboot_idle_s, 0.0)) return fail(e, "plant.reboot_idle_s", c.reboot_idle_s, "must be >= 0");
  if (!finite_at_least(c.contact_period_s, 0.0)) {
    return fail(e, "plant.contact_period_s", c.contact_period_s, "must be >= 0");
  }
  if (!finite_positive(c.bus_voltage_V)) return fail(e, "plant.bus_voltage_V", c.bus_voltage_V, "must be > 0");
  return true;
}

}  // namespace

std::string PlantError::message() const {
  std::ostringstream os;
  os << "key '" << field << "' = " << value << " " << reason;
  return os.str();
}

bool validate(const PlantConfig& c, PlantError* e) {
  return check_model(c.truth, "", e) && check_schedule(c, e) && check_wheels(c, e) && check_drivetrains(c, e) &&
         check_drive(c.drive, e) && check_rates(c.rates, e) && check_noise(c.noise, e) && check_scalars(c, e);
}

bool validate(const PlantConfig& config, std::string* error) {
  PlantError e;
  if (validate(config, &e)) return true;
  *error = e.message();
  return false;
}

std::vector<TruthPhase> effective_schedule(const PlantConfig& config) {
  if (!config.schedule.empty()) return config.schedule;
  return {TruthPhase{"base", 0.0, config.truth}};
}

drivers::WheelConfig wheel_config(const PlantConfig& config) {
  drivers::WheelConfig w;
  w.num_wheels = std::min(config.wheels.size(), drivers::kMaxWheels);
  for (std::size_t i = 0; i < w.num_wheels; ++i) {
    w.wheels[i] =
        drivers::WheelChannel{config.wheels[i].node_id, config.wheels[i].wheel_index, config.wheels[i].drivetrain,
                              config.wheels[i].direction};
  }
  return w;
}

}  // namespace wtim::plant
