#include "wtim/node/sample_builder.h"

#include <cmath>

#include "wtim/estimator/input_noise.h"
#include "wtim/kinematics.h"

namespace wtim::node {

namespace {

using wtim::Channel;

void add_channel(estimator::FitSample* s, Channel c, const TimedValue* v) {
  if (v == nullptr) return;
  s->set(static_cast<int>(c), v->value);
  if (v->sigma > 0.0) {
    s->sigma[static_cast<std::size_t>(c)] = v->sigma;
    s->has_sigma[static_cast<std::size_t>(c)] = true;
  }
}

}  // namespace

WheelSample build_sample(const drivers::WheelMeasurement& m, const RobotInputs& inputs, const NodeConfig& config,
                         bool wheel_stale) {
  WheelSample out;
  out.measurement = m;
  const std::size_t wheel = m.wheel_index;
  estimator::FitSample& s = out.fit;
  s.time_s = m.time_s;
  s.wheel = static_cast<int>(wheel);
  s.omega_rad_s = m.wheel_speed_rad_s;
  s.has_omega = true;
  if (wheel_stale) out.flags |= kFlagStale;
  if (!inputs.wheel_velocity(wheel, m.time_s, &out.velocity)) out.flags |= kFlagMisaligned;
  const double radius_m = config.model.params.radius_m();
  // The encoder turns with the chassis; slip is defined by the wheel's spin
  // over the ground, which adds the chassis's pitch rate (WTIM_BODY_RATE,
  // when published).  The wheel speed itself stays the encoder's: the
  // drivetrain's losses follow the motor's turning in its housing.
  double spin_over_ground_rad_s = m.wheel_speed_rad_s;
  if (const TimedValue* q = inputs.pitch_rate_rad_s(m.time_s)) {
    spin_over_ground_rad_s += q->value;
    out.pitch_rate_sigma_rad_s = q->sigma;
  }
  s.slip = slip_from_speeds(spin_over_ground_rad_s, out.velocity.v_x_m_s, radius_m);
  s.slip_angle_rad = slip_angle_from_velocity(out.velocity.v_x_m_s, out.velocity.v_y_m_s);
  bool load_from_config = false;
  s.load_N = inputs.wheel_load_N(wheel, m.time_s, &load_from_config, &out.load_sigma_N, &out.load_message_time_s);
  if (load_from_config) out.flags |= kFlagLoadFromConfig;
  s.set(static_cast<int>(Channel::kTorque), m.wheel_torque_Nm);
  const double current_std_A = config.sensor_noise[wheel].current_std_A;
  if (current_std_A > 0.0) {  // the wheel's torque from K_t I, through the drivetrain as the drivers convert it
    const drivers::DrivetrainConfig& d = config.wheels.wheels[wheel].drivetrain;
    const bool back_driven = m.wheel_torque_Nm * m.wheel_speed_rad_s < 0.0;
    const double gain = d.torque_constant_Nm_per_A * d.gear_ratio * (back_driven ? 1.0 / d.efficiency : d.efficiency);
    s.sigma[static_cast<std::size_t>(Channel::kTorque)] = gain * current_std_A;
    s.has_sigma[static_cast<std::size_t>(Channel::kTorque)] = true;
  }
  add_channel(&s, Channel::kDrawbar, inputs.drawbar_N(wheel, m.time_s));
  add_channel(&s, Channel::kLateral, inputs.lateral_N(wheel, m.time_s));
  add_channel(&s, Channel::kSinkage, inputs.sinkage_m(wheel, m.time_s));
  return out;
}

void set_input_noise(const NodeConfig& config, WheelSample* s) {
  using estimator::Input;
  const estimator::InputNoiseConfig& cfg = config.noise.input;
  estimator::FitSample& f = s->fit;
  const double speed_std = s->velocity.sigma_m_s > 0.0 ? s->velocity.sigma_m_s : cfg.ground_speed_std_m_s;
  const double block_speed_std = speed_std / std::sqrt(static_cast<double>(std::max(s->block_speed_messages, 1)));
  // The spin over ground: the encoder's error, and the gyro's when its pitch
  // rate was added (its sigma is 0 otherwise), both white per CAN sample.
  const double own_omega_std = config.sensor_noise[s->measurement.wheel_index].omega_std_rad_s;
  const double omega_std = own_omega_std > 0.0 ? own_omega_std : cfg.omega_std_rad_s;
  const double block_spin_std = std::hypot(omega_std, s->pitch_rate_sigma_rad_s) /
                                std::sqrt(static_cast<double>(std::max(s->block_samples, 1)));
  double slip_std = estimator::slip_sigma_from_speeds(f.omega_rad_s, s->velocity.v_x_m_s,
                                                      config.model.params.radius_m(), block_spin_std, block_speed_std);
  if (!(slip_std > 0.0) || !std::isfinite(slip_std)) slip_std = cfg.slip_std;
  double angle_std =
      estimator::slip_angle_sigma_from_velocity(s->velocity.v_x_m_s, s->velocity.v_y_m_s, block_speed_std);
  if (!(angle_std > 0.0) || !std::isfinite(angle_std)) angle_std = cfg.slip_angle_std_rad;
  f.input_sigma[static_cast<std::size_t>(Input::kSlip)] = slip_std;
  f.input_sigma[static_cast<std::size_t>(Input::kSlipAngle)] = angle_std;
  // A block mean of n distinct load messages has sigma / sqrt(n), as the
  // ground speed; the config's sigma (a static split's error) does not
  // average out.
  const double block_load_std =
      s->load_sigma_N / std::sqrt(static_cast<double>(std::max(s->block_load_messages, 1)));
  f.input_sigma[static_cast<std::size_t>(Input::kLoad)] = s->load_sigma_N > 0.0 ? block_load_std : cfg.load_std_N;
}

}  // namespace wtim::node
