#include "wtim/node/messages.h"

#include <algorithm>
#include <cmath>

#include "wtim/node/robot_inputs.h"

namespace wtim::node {

namespace {

constexpr int kStateSize = soil_estimate_t::STATE_SIZE;

/// Where free parameter `id` sits in soil_estimate_t's state vector
/// [c, phi, K, extra...]; -1 if it is beyond the extra slots.
int state_slot(Param id, int* next_extra) {
  switch (id) {
    case Param::kCohesion: return 0;
    case Param::kFrictionAngle: return 1;
    case Param::kShearModulus: return 2;
    default: break;
  }
  if (*next_extra >= soil_estimate_t::MAX_EXTRA_PARAMS) return -1;
  return 3 + (*next_extra)++;
}

std::int64_t clamp_count(std::uint64_t v) {
  return static_cast<std::int64_t>(std::min<std::uint64_t>(v, static_cast<std::uint64_t>(INT64_MAX)));
}

}  // namespace

bool wheel_is_stale(const CanStats& can, std::size_t wheel, double now_s, double timeout_s) {
  const std::int64_t last = can.last_frame_ns[wheel];
  return last == 0 || now_s - static_cast<double>(last) * 1e-9 > timeout_s;
}

wheel_state_t make_wheel_state(const WheelSample& s, const SamplePrediction& p, std::int64_t sequence,
                               double now_s) {
  wheel_state_t m{};
  m.utime = s_to_utime(now_s);
  m.sample_utime = s_to_utime(s.measurement.time_s);
  m.sequence = sequence;
  m.wheel_index = static_cast<std::int8_t>(s.measurement.wheel_index);
  m.flags = s.flags | (p.valid || !p.attempted ? 0 : kFlagModelFailed);
  m.wheel_speed_rad_s = s.measurement.wheel_speed_rad_s;
  m.motor_current_A = s.measurement.motor_current_A;
  m.wheel_torque_Nm = s.measurement.wheel_torque_Nm;
  m.ground_speed_m_s = s.velocity.v_x_m_s;
  m.lateral_speed_m_s = s.velocity.v_y_m_s;
  m.slip = s.fit.slip;
  m.slip_angle_rad = s.fit.slip_angle_rad;
  m.normal_load_N = s.fit.load_N;
  if (!p.valid) return m;
  m.predicted_torque_Nm = p.channels.torque_Nm;
  m.predicted_drawbar_N = p.channels.drawbar_N;
  m.predicted_lateral_N = p.channels.lateral_N;
  m.predicted_sinkage_m = p.channels.sinkage_m;
  m.entry_angle_rad = p.entry_angle_rad;
  m.exit_angle_rad = p.exit_angle_rad;
  m.torque_residual_Nm = m.wheel_torque_Nm - m.predicted_torque_Nm;
  m.normalized_residual = p.torque_sigma_Nm > 0.0 ? m.torque_residual_Nm / p.torque_sigma_Nm : 0.0;
  return m;
}

soil_estimate_t make_soil_estimate(const EstimateContext& c, std::int64_t sequence, double now_s) {
  const estimator::OnlineEstimate& e = *c.estimate;
  soil_estimate_t m{};
  m.utime = s_to_utime(now_s);
  m.sequence = sequence;
  m.estimate_utime = s_to_utime(c.newest_sample_s);
  std::array<int, estimator::kMaxFreeParams> slot{};
  int extra = 0;
  for (int i = 0; i < e.size; ++i) {
    const Param id = c.free->id(i);
    slot[static_cast<std::size_t>(i)] = state_slot(id, &extra);
    const int k = slot[static_cast<std::size_t>(i)];
    const double v = e.value_si[static_cast<std::size_t>(i)], sd = e.std_si[static_cast<std::size_t>(i)];
    if (k == 0) m.cohesion_Pa = v, m.cohesion_sigma_Pa = sd;
    if (k == 1) m.friction_angle_rad = v, m.friction_angle_sigma_rad = sd;
    if (k == 2) m.shear_modulus_m = v, m.shear_modulus_sigma_m = sd;
    if (k >= 3) {
      m.extra_param_id[k - 3] = static_cast<std::int32_t>(id);
      m.extra_param_value[k - 3] = v;
      m.extra_param_sigma[k - 3] = sd;
    }
  }
  m.num_extra_params = static_cast<std::int8_t>(extra);
  for (int i = 0; i < e.size; ++i) {
    for (int j = 0; j < e.size; ++j) {
      const int a = slot[static_cast<std::size_t>(i)], b = slot[static_cast<std::size_t>(j)];
      if (a >= 0 && b >= 0 && a < kStateSize && b < kStateSize) m.covariance[a][b] = e.covariance_si(i, j);
    }
  }
  std::int32_t q = c.extra_quality_flags;
  if (e.converged && !c.hold_converged) q |= soil_estimate_t::QUALITY_CONVERGED;
  if (!e.excitation_sufficient) q |= soil_estimate_t::QUALITY_LOW_EXCITATION;
  m.quality_flags = q;
  m.covariance_kind = static_cast<std::int8_t>(e.covariance_kind);  // CovarianceKind's order is the message's
  m.disagreeing_wheels = c.disagreeing_wheels;
  m.wheels_used = c.wheels_used;
  m.residual_rms_Nm = c.residual_rms_Nm;
  m.terrain_class_id = c.terrain_class_id;
  m.terrain_class_confidence = c.terrain != nullptr ? c.terrain->confidence : 0.0;
  return m;
}

health_t make_health(const HealthContext& c, std::int64_t sequence) {
  const CanStats& can = *c.can;
  const NodeCounters& n = *c.counters;
  health_t m{};
  m.utime = s_to_utime(c.now_s);
  m.sequence = sequence;
  m.can_bus_state = c.bus_open ? static_cast<std::int8_t>(can.bus_state) : health_t::BUS_NOT_OPEN;
  m.can_bus_off_count = clamp_count(can.bus_off_count);
  m.can_restart_count = clamp_count(can.restart_count);
  m.can_error_frames = clamp_count(can.error_frames);
  m.can_frames_received = clamp_count(can.frames_received);
  m.can_frames_accepted = clamp_count(can.frames_accepted);
  for (std::size_t r = 0; r < drivers::kNumRejectReasons && r < health_t::NUM_REJECT_REASONS; ++r) {
    m.can_rejected[r] = clamp_count(can.rejected.counts[r]);
  }
  m.transport_errors = clamp_count(n.transport_errors);
  m.can_kernel_drops = clamp_count(n.kernel_drops);
  m.queue_overflows = clamp_count(n.queue_overflows);
  m.misaligned_samples = clamp_count(n.misaligned_samples);
  m.num_wheels = static_cast<std::int8_t>(c.num_wheels);
  for (std::size_t w = 0; w < c.num_wheels; ++w) {
    m.wheel_stale[w] = wheel_is_stale(can, w, c.now_s, c.wheel_stale_s);
    const std::int64_t last = can.last_frame_ns[w];
    m.wheel_last_frame_age_s[w] = last == 0 ? -1.0 : c.now_s - static_cast<double>(last) * 1e-9;
  }
  m.stale_inputs = c.stale_inputs;
  m.estimator_status = c.estimator_status;
  m.estimator_last_error = c.estimator_last_error;
  m.estimator_step_time_s = c.estimator_step_time_s;
  m.cpu_load = c.cpu_load;
  m.can_measurements = clamp_count(can.measurements);
  m.can_skewed_pairs = clamp_count(can.skewed_pairs);
  m.stale_samples = clamp_count(n.stale_samples);
  m.input_rejects = clamp_count(n.input_rejects);
  m.gate_rejects = clamp_count(n.gate_rejects);
  m.samples_used = clamp_count(n.samples_used);
  m.estimator_solves = clamp_count(n.estimator_solves);
  m.changes_detected = clamp_count(n.changes_detected);
  m.replay_malformed_lines = clamp_count(n.replay_malformed_lines);
  m.replay_frames_time_backwards = clamp_count(n.replay_frames_time_backwards);
  m.replay_time_jumps = clamp_count(n.replay_time_jumps);
  m.replay_lcm_corrupt_events = clamp_count(n.replay_lcm_corrupt_events);
  for (std::size_t w = 0; w < c.num_wheels; ++w) {
    m.wheel_drive_resets[w] = clamp_count(can.drive_resets[w]);
    m.wheel_frame_gaps[w] = clamp_count(can.wheel_frame_gaps[w]);
    m.wheel_stale_events[w] = c.stale_events != nullptr ? clamp_count((*c.stale_events)[w]) : 0;
    const double rate_hz = c.frame_rate_hz != nullptr ? (*c.frame_rate_hz)[w] : 0.0;
    m.wheel_frame_rate_hz[w] = rate_hz;
    m.wheel_frame_loss[w] = frame_loss(rate_hz, c.expected_frame_rate_hz);
  }
  return m;
}

double frame_loss(double rate_hz, double expected_hz) {
  if (!(expected_hz > 0.0) || rate_hz < 0.0) return -1.0;
  return std::clamp(1.0 - rate_hz / expected_hz, 0.0, 1.0);
}

}  // namespace wtim::node
