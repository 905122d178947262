#include "wtim/node/robot_inputs.h"

#include <algorithm>
#include <cmath>

namespace wtim::node {

namespace {

bool finite_all(std::initializer_list<double> values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

bool fresh(double then_s, double now_s, double timeout_s) { return now_s - then_s <= timeout_s; }

}  // namespace

InputReject RobotInputs::count(InputReject r) {
  if (r != InputReject::kNone) ++rejected_;
  return r;
}

InputReject RobotInputs::on_ground_speed(const ground_speed_t& m) {
  if (!finite_all({m.v_x_m_s, m.v_y_m_s, m.yaw_rate_rad_s})) return count(InputReject::kNotFinite);
  if (m.num_wheels < 0 || m.num_wheels > ground_speed_t::MAX_WHEELS) return count(InputReject::kBadWheel);
  for (int i = 0; i < m.num_wheels; ++i) {
    if (m.wheel_valid[i] && !finite_all({m.wheel_v_x_m_s[i], m.wheel_v_y_m_s[i]})) {
      return count(InputReject::kNotFinite);
    }
  }
  const double t = utime_to_s(m.utime);
  if (num_speeds_ > 0 && t <= speeds_[newest_].time_s) return count(InputReject::kOutOfOrder);
  if (num_speeds_ > 0 && t - speeds_[newest_].time_s <= config_->timeouts.input_stale_s) {
    const ground_speed_t& prev = speeds_[newest_].msg;
    distance_m_ += (t - speeds_[newest_].time_s) * 0.5 *
                   (std::hypot(prev.v_x_m_s, prev.v_y_m_s) + std::hypot(m.v_x_m_s, m.v_y_m_s));
  }
  newest_ = num_speeds_ == 0 ? 0 : (newest_ + 1) % kHistory;
  speeds_[newest_] = {t, m};
  if (num_speeds_ < kHistory) ++num_speeds_;
  return InputReject::kNone;
}

InputReject RobotInputs::on_wheel_load(const wheel_load_t& m) {
  if (m.num_wheels < 0 || m.num_wheels > wheel_load_t::MAX_WHEELS) return count(InputReject::kBadWheel);
  for (int i = 0; i < m.num_wheels; ++i) {
    if (m.valid[i] && !(std::isfinite(m.normal_load_N[i]) && m.normal_load_N[i] >= 0.0)) {
      return count(InputReject::kNotFinite);
    }
  }
  loads_ = m;
  loads_time_s_ = utime_to_s(m.utime);
  return InputReject::kNone;
}

InputReject RobotInputs::on_attitude(const attitude_t& m) {
  if (!finite_all({m.roll_rad, m.pitch_rad, m.yaw_rad})) return count(InputReject::kNotFinite);
  attitude_ = m;
  attitude_time_s_ = utime_to_s(m.utime);
  return InputReject::kNone;
}

InputReject RobotInputs::on_body_rate(const body_rate_t& m) {
  if (!finite_all({m.roll_rate_rad_s, m.pitch_rate_rad_s, m.yaw_rate_rad_s, m.sigma_rad_s})) {
    return count(InputReject::kNotFinite);
  }
  const double t = utime_to_s(m.utime);
  if (pitch_rate_[0].valid && t <= pitch_rate_[0].time_s) return count(InputReject::kOutOfOrder);
  pitch_rate_[1] = pitch_rate_[0];
  pitch_rate_[0] = {t, m.pitch_rate_rad_s, m.sigma_rad_s > 0.0 ? m.sigma_rad_s : 0.0, true};
  return InputReject::kNone;
}

InputReject RobotInputs::on_drawbar(const drawbar_t& m) {
  // A whole-vehicle pull (wheel_index -1) cannot be split among the wheels
  // without a model of their shares, so only per-wheel pulls are used.
  if (m.wheel_index < 0 || static_cast<std::size_t>(m.wheel_index) >= config_->wheels.num_wheels) {
    return count(InputReject::kBadWheel);
  }
  if (!finite_all({m.drawbar_pull_N, m.lateral_force_N, m.sigma_N})) return count(InputReject::kNotFinite);
  const double t = utime_to_s(m.utime);
  const auto i = static_cast<std::size_t>(m.wheel_index);
  drawbar_[i] = {t, m.drawbar_pull_N, m.sigma_N, true};
  lateral_[i] = {t, m.lateral_force_N, m.sigma_N, true};
  drawbar_time_s_ = t;
  return InputReject::kNone;
}

InputReject RobotInputs::on_sinkage(const sinkage_t& m) {
  if (m.wheel_index < 0 || static_cast<std::size_t>(m.wheel_index) >= config_->wheels.num_wheels) {
    return count(InputReject::kBadWheel);
  }
  if (!finite_all({m.sinkage_m, m.sigma_m})) return count(InputReject::kNotFinite);
  const double t = utime_to_s(m.utime);
  sinkage_[static_cast<std::size_t>(m.wheel_index)] = {t, m.sinkage_m, m.sigma_m, true};
  sinkage_time_s_ = t;
  return InputReject::kNone;
}

WheelVelocity RobotInputs::velocity_of(const ground_speed_t& m, std::size_t wheel) const {
  const double sigma = m.sigma_m_s > 0.0 ? m.sigma_m_s : 0.0;
  if (m.source == ground_speed_t::SOURCE_PER_WHEEL && static_cast<int>(wheel) < m.num_wheels &&
      m.wheel_valid[wheel]) {
    return {m.wheel_v_x_m_s[wheel], m.wheel_v_y_m_s[wheel], sigma};
  }
  // Rigid body: v_wheel = v + omega_z x p_wheel (wheels steered straight ahead).
  const WheelPlacement& p = config_->placement[wheel];
  return {m.v_x_m_s - m.yaw_rate_rad_s * p.y_m, m.v_y_m_s + m.yaw_rate_rad_s * p.x_m, sigma};
}

bool RobotInputs::wheel_velocity(std::size_t wheel, double time_s, WheelVelocity* out) const {
  if (num_speeds_ == 0) return false;
  const double tol = config_->timeouts.align_tolerance_s;
  // Walk from the newest back to the first message at or before time_s.
  std::size_t after = newest_;
  for (std::size_t k = 0; k < num_speeds_; ++k) {
    const std::size_t i = (newest_ + kHistory - k) % kHistory;
    const GroundSpeed& g = speeds_[i];
    if (g.time_s > time_s) {
      after = i;
      continue;
    }
    WheelVelocity a = velocity_of(g.msg, wheel);
    a.message_time_s = g.time_s;
    if (k == 0) {  // newer than every message: hold the newest for at most tol
      if (time_s - g.time_s > tol) return false;
      *out = a;
      return true;
    }
    const GroundSpeed& h = speeds_[after];
    WheelVelocity b = velocity_of(h.msg, wheel);
    b.message_time_s = h.time_s;
    const double span = h.time_s - g.time_s;
    if (span > 2.0 * tol) {  // a gap in the ground speed: only a near neighbour counts
      if (time_s - g.time_s <= tol) *out = a;
      else if (h.time_s - time_s <= tol) *out = b;
      else return false;
      return true;
    }
    const double w = span > 0.0 ? (time_s - g.time_s) / span : 0.0;
    *out = {a.v_x_m_s + w * (b.v_x_m_s - a.v_x_m_s), a.v_y_m_s + w * (b.v_y_m_s - a.v_y_m_s),
            std::max(a.sigma_m_s, b.sigma_m_s), g.time_s};
    return true;
  }
  // Older than every message kept.
  const GroundSpeed& oldest = speeds_[after];
  if (oldest.time_s - time_s > tol) return false;
  *out = velocity_of(oldest.msg, wheel);
  out->message_time_s = oldest.time_s;
  return true;
}

double RobotInputs::wheel_load_N(std::size_t wheel, double time_s, bool* from_config, double* sigma_N,
                                 double* message_time_s) const {
  if (sigma_N != nullptr) *sigma_N = 0.0;
  if (message_time_s != nullptr) *message_time_s = -1e300;
  if (fresh(loads_time_s_, time_s, config_->timeouts.input_stale_s) && static_cast<int>(wheel) < loads_.num_wheels &&
      loads_.valid[wheel]) {
    *from_config = false;
    if (sigma_N != nullptr && loads_.sigma_N[wheel] > 0.0) *sigma_N = loads_.sigma_N[wheel];
    if (message_time_s != nullptr) *message_time_s = loads_time_s_;
    return loads_.normal_load_N[wheel];
  }
  *from_config = true;
  double load = config_->static_load_N[wheel];
  // On a slope the weight's component normal to the ground is W cos(roll)
  // cos(pitch); the transfer of load between axles needs the centre of mass
  // height, which the config does not give, so it is not modelled.
  if (fresh(attitude_time_s_, time_s, config_->timeouts.input_stale_s)) {
    load *= std::cos(attitude_.roll_rad) * std::cos(attitude_.pitch_rad);
  }
  return load;
}

const TimedValue* RobotInputs::aligned(const std::array<TimedValue, drivers::kMaxWheels>& v, std::size_t wheel,
                                       double time_s) const {
  const TimedValue& x = v[wheel];
  if (!x.valid || std::abs(x.time_s - time_s) > config_->timeouts.align_tolerance_s) return nullptr;
  return &x;
}

const TimedValue* RobotInputs::drawbar_N(std::size_t wheel, double time_s) const {
  return aligned(drawbar_, wheel, time_s);
}
const TimedValue* RobotInputs::lateral_N(std::size_t wheel, double time_s) const {
  return aligned(lateral_, wheel, time_s);
}
const TimedValue* RobotInputs::sinkage_m(std::size_t wheel, double time_s) const {
  return aligned(sinkage_, wheel, time_s);
}

const TimedValue* RobotInputs::pitch_rate_rad_s(double time_s) const {
  const TimedValue* best = nullptr;
  for (const TimedValue& r : pitch_rate_) {
    if (!r.valid || std::abs(r.time_s - time_s) > config_->timeouts.align_tolerance_s) continue;
    if (best == nullptr || std::abs(r.time_s - time_s) < std::abs(best->time_s - time_s)) best = &r;
  }
  return best;
}

std::int32_t RobotInputs::stale_inputs(double now_s) const {
  const double timeout = config_->timeouts.input_stale_s;
  const auto stale = [&](double then_s) { return then_s > -1e299 && !fresh(then_s, now_s, timeout); };
  std::int32_t bits = 0;
  if (num_speeds_ == 0 || !fresh(speeds_[newest_].time_s, now_s, timeout)) bits |= kInputGroundSpeed;
  if (stale(loads_time_s_)) bits |= kInputWheelLoad;
  if (stale(attitude_time_s_)) bits |= kInputAttitude;
  if (stale(pitch_rate_[0].time_s)) bits |= kInputBodyRate;
  if (stale(drawbar_time_s_)) bits |= kInputDrawbar;
  if (stale(sinkage_time_s_)) bits |= kInputSinkage;
  return bits;
}

void RobotInputs::reset() {
  const std::uint64_t rejected = rejected_;
  const double distance_m = distance_m_;
  *this = RobotInputs(config_);
  rejected_ = rejected;
  distance_m_ = distance_m;
}

}  // namespace wtim::node
