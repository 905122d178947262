#include "wtim/node/sample_averager.h"

#include <cmath>

namespace wtim::node {

namespace {

/// Timestamps that are multiples of the telemetry period in float are not
/// exact: a block closes a hair early rather than one sample late.
constexpr double kPeriodSlack = 1e-6;

void add_measurement(const drivers::WheelMeasurement& m, drivers::WheelMeasurement* sum) {
  sum->motor_speed_rad_s += m.motor_speed_rad_s;
  sum->wheel_speed_rad_s += m.wheel_speed_rad_s;
  sum->motor_current_A += m.motor_current_A;
  sum->motor_torque_Nm += m.motor_torque_Nm;
  sum->wheel_torque_Nm += m.wheel_torque_Nm;
}

/// Counts the distinct messages (by time) the n samples of a block came from.
void count_message(int n, double message_time_s, double* last_message_s, int* messages) {
  if (message_time_s == *last_message_s) return;
  *messages = n == 1 ? 1 : *messages + 1;
  *last_message_s = message_time_s;
}

void scale_measurement(double k, drivers::WheelMeasurement* m) {
  m->motor_speed_rad_s *= k;
  m->wheel_speed_rad_s *= k;
  m->motor_current_A *= k;
  m->motor_torque_Nm *= k;
  m->wheel_torque_Nm *= k;
}

}  // namespace

void SampleAverager::start(const WheelSample& s) {
  n_ = 0;
  start_s_ = s.fit.time_s;
  sum_ = WheelSample{};
  channel_n_.fill(0);
  sigma_sq_sum_.fill(0.0);
  sigma_n_.fill(0);
  last_speed_message_s_ = -1e300;
  last_load_message_s_ = -1e300;
}

bool SampleAverager::add(const WheelSample& s, WheelSample* out) {
  if (period_s_ <= 0.0) {
    *out = s;
    return true;
  }
  const bool closes = n_ > 0 && s.fit.time_s - start_s_ >= period_s_ * (1.0 - kPeriodSlack);
  if (closes) finish(out);
  if (n_ == 0 || closes) start(s);
  accumulate(s);
  return closes;
}

void SampleAverager::accumulate(const WheelSample& s) {
  ++n_;
  // Identity, time, flags and torque source are the newest sample's.
  const drivers::WheelMeasurement sums = sum_.measurement;
  sum_.measurement = s.measurement;
  sum_.measurement.motor_speed_rad_s = sums.motor_speed_rad_s;
  sum_.measurement.wheel_speed_rad_s = sums.wheel_speed_rad_s;
  sum_.measurement.motor_current_A = sums.motor_current_A;
  sum_.measurement.motor_torque_Nm = sums.motor_torque_Nm;
  sum_.measurement.wheel_torque_Nm = sums.wheel_torque_Nm;
  add_measurement(s.measurement, &sum_.measurement);
  sum_.flags |= s.flags;
  sum_.velocity.v_x_m_s += s.velocity.v_x_m_s;
  sum_.velocity.v_y_m_s += s.velocity.v_y_m_s;
  sum_.velocity.sigma_m_s += s.velocity.sigma_m_s;
  sum_.load_sigma_N += s.load_sigma_N;
  sum_.pitch_rate_sigma_rad_s += s.pitch_rate_sigma_rad_s;
  sum_.block_samples = n_;
  // Samples interpolate between ground-speed messages, or hold the last load
  // message; a new message is a new, independent error.
  count_message(n_, s.velocity.message_time_s, &last_speed_message_s_, &sum_.block_speed_messages);
  count_message(n_, s.load_message_time_s, &last_load_message_s_, &sum_.block_load_messages);
  estimator::FitSample& f = sum_.fit;
  f.time_s = s.fit.time_s;
  f.wheel = s.fit.wheel;
  f.slip += s.fit.slip;
  f.slip_angle_rad += s.fit.slip_angle_rad;
  f.load_N += s.fit.load_N;
  f.omega_rad_s += s.fit.omega_rad_s;
  f.has_omega = f.has_omega || s.fit.has_omega;
  for (int c = 0; c < kNumChannels; ++c) {
    if (!s.fit.has(c)) continue;
    const auto k = static_cast<std::size_t>(c);
    f.value[k] += s.fit.value[k];
    ++channel_n_[k];
    if (s.fit.has_sigma[k]) sigma_sq_sum_[k] += s.fit.sigma[k] * s.fit.sigma[k], ++sigma_n_[k];
  }
}

void SampleAverager::finish(WheelSample* out) const {
  const double inv = 1.0 / n_;
  WheelSample m = sum_;
  scale_measurement(inv, &m.measurement);
  m.velocity.v_x_m_s *= inv;
  m.velocity.v_y_m_s *= inv;
  m.velocity.sigma_m_s *= inv;
  m.load_sigma_N *= inv;
  m.pitch_rate_sigma_rad_s *= inv;
  estimator::FitSample& f = m.fit;
  f.slip *= inv;
  f.slip_angle_rad *= inv;
  f.load_N *= inv;
  f.omega_rad_s *= inv;
  f.present = 0;
  for (int c = 0; c < kNumChannels; ++c) {
    const auto k = static_cast<std::size_t>(c);
    f.has_sigma[k] = false;
    f.sigma[k] = 0.0;
    if (channel_n_[k] == 0) continue;
    f.set(c, sum_.fit.value[k] / channel_n_[k]);
    // The sigma of a mean of independent samples: sqrt(sum sigma^2) / n.
    if (sigma_n_[k] == channel_n_[k]) {
      f.sigma[k] = std::sqrt(sigma_sq_sum_[k]) / channel_n_[k];
      f.has_sigma[k] = true;
    }
  }
  *out = m;
}

}  // namespace wtim::node
