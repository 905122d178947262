#include "wtim/node/estimation_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <utility>

#include "wtim/constants.h"
#include "wtim/estimator/estimator_config.h"
#include "wtim/measurement.h"

namespace wtim::node {

namespace {

/// Disagreement gate of ResidualTracker, in standard errors of the mean:
/// a white Gaussian residual passes it with probability 6e-5 per wheel and
/// estimate (two-sided).
constexpr double kDisagreeSigmas = 4.0;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool due(double last_s, double now_s, double rate_hz) { return now_s - last_s >= 1.0 / rate_hz; }

/// The median of the first `n` (1..kMaxWheels) entries, which it sorts.  An
/// insertion sort: GCC 12 reports a false array-bounds error for std::sort on
/// a prefix of a std::array.
double median_of(std::array<double, drivers::kMaxWheels>* v, std::size_t n) {
  std::array<double, drivers::kMaxWheels>& a = *v;
  for (std::size_t i = 1; i < n; ++i) {
    for (std::size_t j = i; j > 0 && a[j - 1] > a[j]; --j) std::swap(a[j - 1], a[j]);
  }
  return n % 2 == 1 ? a[n / 2] : 0.5 * (a[n / 2 - 1] + a[n / 2]);
}

}  // namespace

void ResidualTracker::add(std::size_t wheel, double residual_Nm) {
  count[wheel] += 1.0;
  const double a = 1.0 / std::min(count[wheel], kSamples);
  mean_Nm[wheel] += a * (residual_Nm - mean_Nm[wheel]);
  mean_sq_Nm2[wheel] += a * (residual_Nm * residual_Nm - mean_sq_Nm2[wheel]);
  if (count[wheel] > 1.0) {
    const double b = 1.0 / std::min(count[wheel] - 1.0, kSamples);
    lag_product_Nm2[wheel] += b * (residual_Nm * last_Nm[wheel] - lag_product_Nm2[wheel]);
  }
  last_Nm[wheel] = residual_Nm;
}

double ResidualTracker::long_run_factor(std::size_t wheel) const {
  const double m = mean_Nm[wheel];
  const double variance = mean_sq_Nm2[wheel] - m * m;
  const double n = effective_samples(wheel);
  if (!(variance > 0.0) || n < 4.0) return 1.0;
  // The lag-1 autocorrelation of n samples about their own mean is biased
  // low by about (1 + 3 rho) / n (Kendall 1954): undone here, since at rho
  // 0.9 and n 99 it halves the factor.
  const double sample_rho = (lag_product_Nm2[wheel] - m * m) / variance;
  const double rho = std::clamp((sample_rho + 1.0 / n) / (1.0 - 3.0 / n), 0.0, kMaxLagCorrelation);
  return (1.0 + rho) / (1.0 - rho);
}

double ResidualTracker::rms_Nm(std::size_t num_wheels) const {
  double sum = 0.0;
  int n = 0;
  for (std::size_t w = 0; w < num_wheels; ++w) {
    if (seen(w)) sum += mean_sq_Nm2[w], ++n;
  }
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

std::int32_t ResidualTracker::disagreeing_wheels(std::size_t num_wheels) const {
  // Each wheel against the median of the others' means, so that one wheel
  // that stands out does not drag the reference of the rest with it (with a
  // mean over the fleet, a 0.5 N.m offset on one wheel of four flagged all
  // four).  Two wheels cannot say which of them is off: both are flagged.
  std::array<double, drivers::kMaxWheels> variance{};  // of each wheel's mean
  std::array<bool, drivers::kMaxWheels> tested{};
  for (std::size_t w = 0; w < num_wheels; ++w) {
    tested[w] = count[w] >= kMinSamples;
    const double scatter = std::max(mean_sq_Nm2[w] - mean_Nm[w] * mean_Nm[w], 0.0);
    // An AR(1) long-run factor: on the MuJoCo rover the residuals follow the
    // slip sweep (4 s), and with the white-noise variance one wheel of four
    // was flagged on 7.5 % of seed 3's estimates on an unchanged soil.
    variance[w] = long_run_factor(w) * scatter / effective_samples(w);
  }
  std::int32_t mask = 0;
  std::array<double, drivers::kMaxWheels> others{};
  for (std::size_t w = 0; w < num_wheels; ++w) {
    if (!tested[w]) continue;
    std::size_t n = 0;
    double others_variance = 0.0;
    for (std::size_t o = 0; o < num_wheels; ++o) {
      if (o == w || !tested[o]) continue;
      others[n++] = mean_Nm[o];
      others_variance += variance[o];
    }
    if (n == 0) continue;
    const double median = median_of(&others, n);
    // A median of n means varies as pi/2 sigma^2 / n (asymptotically; 0.45
    // sigma^2 against 0.52 for n = 3); one other wheel is itself.
    const double median_variance = (n == 1 ? 1.0 : 0.5 * kPi / static_cast<double>(n)) * others_variance / static_cast<double>(n);
    const double standard_error = std::sqrt(variance[w] + median_variance);
    if (std::abs(mean_Nm[w] - median) > kDisagreeSigmas * standard_error) mask |= std::int32_t{1} << w;
  }
  return mask;
}

bool EstimationLoop::init(const NodeConfig& config, MessageSink* sink, std::string* error) {
  config_ = &config;
  sink_ = sink;
  inputs_ = std::make_unique<RobotInputs>(&config);
  try {
    library_ = estimator::SoilLibrary::load(config.soil_library_path);
  } catch (const std::exception& e) {
    *error = std::string("soil library: ") + e.what();
    return false;
  }
  averagers_.fill(SampleAverager(config.sample_rate_hz > 0.0 ? 1.0 / config.sample_rate_hz : 0.0));
  double front_m = config.placement[0].x_m, rear_m = config.placement[0].x_m;
  for (std::size_t w = 1; w < config.wheels.num_wheels; ++w) {
    front_m = std::max(front_m, config.placement[w].x_m);
    rear_m = std::min(rear_m, config.placement[w].x_m);
  }
  wheelbase_m_ = front_m - rear_m;
  ff_inputs_ = std::make_unique<FeedForwardInputs>(config);
  ff_path_ = std::make_unique<FeedForwardPath>(config, ff_inputs_.get());
  if (!estimator_.init(config.model, config.free, config.prior, config.noise, config.online)) {
    *error = "estimator: " + estimator_.error();
    return false;
  }
  return true;
}

Params<double> EstimationLoop::current_params() const {
  const estimator::OnlineEstimate& e = estimator_.estimate();
  return e.valid ? estimator_.model().with(e.value_si.data()) : config_->model.params;
}

SamplePrediction EstimationLoop::predict(const WheelSample& s) {
  SamplePrediction p;
  const std::size_t w = s.measurement.wheel_index;
  EquilibriumSettings settings;
  settings.initial_sinkage_m = warm_sinkage_m_[w];
  EquilibriumResult r;
  const Params<double> params = current_params();
  const Status st = solve_equilibrium(params, config_->model.options, s.fit.load_N, s.fit.slip, s.fit.slip_angle_rad,
                                      settings, &r);
  if (!st.ok()) {
    last_error_ = static_cast<std::int32_t>(st.code);
    return p;
  }
  warm_sinkage_m_[w] = r.output.sinkage_m;
  p.valid = true;
  p.channels = predict_channels(params, config_->model.options, r.output, s.measurement.wheel_speed_rad_s);
  p.entry_angle_rad = r.output.theta_f_rad;
  p.exit_angle_rad = r.output.theta_r_rad;
  if (estimator_.estimate().valid) p.torque_sigma_Nm = estimator_.residual_sigma(s.fit, Channel::kTorque, r.output.sinkage_m);
  return p;
}

void EstimationLoop::on_measurement(const drivers::WheelMeasurement& m) {
  if (!ff_on_thread_) {  // at the sample's own time: a replay runs at log time
    traction_ff_t ff;
    if (ff_path_->on_sample(m, m.time_s, &ff)) {
      sink_->publish(ff);
      ff_path_->published(ff, m.time_s);
    }
  }
  drivers::WheelMeasurement early;
  if (aligner_.push(m, &early)) process(early);
  release_aligned(m.time_s);
}

void EstimationLoop::release_aligned(double now_s) {
  drivers::WheelMeasurement m;
  const Timeouts& t = config_->timeouts;
  const double wait_s = std::min(t.align_wait_s, t.align_tolerance_s);
  while (aligner_.pop_ready(inputs_->newest_ground_speed_s(), now_s, wait_s, &m)) {
    process(m);
  }
}

void EstimationLoop::process(const drivers::WheelMeasurement& m) {
  const std::size_t w = m.wheel_index;
  const WheelSample s = build_sample(m, *inputs_, *config_, stale_[w]);
  if (s.flags & kFlagMisaligned) ++counters_.misaligned_samples;
  if (s.flags & kFlagStale) ++counters_.stale_samples;
  if (!s.usable()) {  // reported one by one, so that a subscriber sees why
    publish_wheel_state(s);
    return;
  }
  WheelSample block;
  if (!averagers_[w].add(s, &block)) return;
  set_input_noise(*config_, &block);  // the block's own: its errors average as their sources do
  restart_behind_trailing_axle(block.fit.time_s);
  if (estimator_.push(block.fit) == estimator::PushResult::kAccepted) {
    ++counters_.samples_used;
    wheel_fused_[w] = true;
    // The estimate's age is that of the newest CAN frame it contains.
    newest_sample_s_ = std::max(newest_sample_s_, block.fit.time_s);
  } else {
    ++counters_.gate_rejects;
  }
  publish_wheel_state(block);
}

void EstimationLoop::publish_wheel_state(const WheelSample& s) {
  const std::size_t w = s.measurement.wheel_index;
  // A sample the node cannot use goes out without a prediction: its slip or
  // its wheel is not to be trusted, and it costs no solve (predict()).
  const bool used = s.usable();
  SamplePrediction p;
  if (used) {
    p = predict(s);
  } else {
    p.attempted = false;
  }
  // Against an estimate only: residuals against the config's start soil
  // lingered in the means and flagged the demo's wheels for its first 16 s.
  if (p.valid && used && estimator_.estimate().valid) residuals_.add(w, s.measurement.wheel_torque_Nm - p.channels.torque_Nm);
  sink_->publish(make_wheel_state(s, p, wheel_sequence_[w]++, s.measurement.time_s));
}

void EstimationLoop::update_watchdog(double now_s, const CanStats& can) {
  // A wheel is stale while its frames are missing, or its drive is out of
  // closed-loop control (ODrive heartbeat), and for one more timeout after it
  // recovers: the first samples after a reboot are not trusted.
  for (std::size_t w = 0; w < config_->wheels.num_wheels; ++w) {
    const std::uint8_t state = can.axis_state[w];
    const bool out_of_control =
        state != drivers::odrive::kAxisStateUndefined && state != drivers::odrive::kAxisStateClosedLoop;
    const bool silent = wheel_is_stale(can, w, now_s, config_->timeouts.wheel_stale_s);
    if (silent || out_of_control) {
      // A trip is a fault once the wheel has been heard from, not the silence before its first frame.
      if (!stale_[w] && can.last_frame_ns[w] != 0) ++stale_events_[w];
      stale_[w] = true;
      healthy_since_s_[w] = now_s;
    } else if (stale_[w] && now_s - healthy_since_s_[w] >= config_->timeouts.wheel_stale_s) {
      stale_[w] = false;
    }
  }
}

void EstimationLoop::tick(double now_s, const CanStats& can) {
  release_aligned(now_s);
  update_watchdog(now_s, can);
  counters_.input_rejects = inputs_->rejected() + refused_inputs_;
  if (estimator_.solve_due()) solve();
  if (estimate_pending_ && due(last_estimate_pub_s_, now_s, config_->rates.soil_estimate_hz)) {
    publish_estimate(now_s);
  }
  // After the estimate went out: the tabulation (~9 ms) delays only the next solve.
  if (table_due_) tabulate_feed_forward();
  update_feed_forward_inputs(now_s);
  if (!ff_on_thread_) {
    traction_ff_t ff;
    if (ff_path_->on_clock(now_s, &ff)) sink_->publish(ff);
  }
  if (due(last_health_pub_s_, now_s, config_->rates.health_hz)) publish_health(now_s, can);
}

void EstimationLoop::flush(double now_s, const CanStats& can) {
  drivers::WheelMeasurement m;
  while (aligner_.pop(&m)) process(m);  // the last ones, with the ground speed there is
  counters_.input_rejects = inputs_->rejected() + refused_inputs_;
  if (estimate_pending_) publish_estimate(now_s);
  publish_health(now_s, can);
}

void EstimationLoop::solve() {
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t changes_before = estimator_.changes_detected();
  const bool solved = estimator_.update();
  step_time_s_ = seconds_since(t0);
  if (solved) solved_newest_sample_s_ = newest_sample_s_;
  counters_.changes_detected = estimator_.changes_detected();
  if (estimator_.changes_detected() != changes_before) {
    // The window restarted at the change: subscribers see it as a reset.
    window_restarted();
    change_at_distance_m_ = inputs_->distance_travelled_m();
    trailing_restart_at_m_ = wheelbase_m_ > 0.0 ? change_at_distance_m_ + wheelbase_m_
                                                : std::numeric_limits<double>::infinity();
  }
  if (!solved) return;
  ++counters_.estimator_solves;
  const estimator::OnlineEstimate& e = estimator_.estimate();
  if (e.valid && library_) {
    const int n = e.size;
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = e.value_si[static_cast<std::size_t>(i)];
    terrain_ = estimator::classify(*library_, estimator_.free(), v, e.covariance_si.topLeftCorner(n, n), &estimator_.prior());
  }
  estimate_pending_ = e.valid;
  table_due_ = e.valid;
}

void EstimationLoop::restart_behind_trailing_axle(double time_s) {
  if (inputs_->distance_travelled_m() < trailing_restart_at_m_) return;
  trailing_restart_at_m_ = std::numeric_limits<double>::infinity();
  estimator_.restart_from(time_s);
  window_restarted();
  ++counters_.trailing_restarts;
}

void EstimationLoop::window_restarted() {
  residuals_.reset();
  wheel_fused_.fill(false);
  reset_flag_ = true;  // the next estimate carries QUALITY_RESET
}

void EstimationLoop::feed_forward_on_thread() {
  ff_on_thread_ = true;
  tabulator_ = std::make_unique<FeedForwardTabulator>(ff_inputs_.get(), feed_forward_grid(*config_), config_->real_time);
}

double EstimationLoop::feed_forward_table_build_s() const {
  return tabulator_ ? tabulator_->last_build_s() : ff_table_build_s_;
}

void EstimationLoop::tabulate_feed_forward() {
  const estimator::OnlineEstimate& e = estimator_.estimate();
  TableRequest r;
  r.model = estimator_.model();
  r.theta_si = e.value_si;
  r.covariance_si = e.covariance_si.topLeftCorner(e.size, e.size);
  r.range = {e.slip_min, e.slip_max, e.load_min_N, e.load_max_N};
  // The soil_estimate_t of this solve: published already, or the next one.
  r.estimate_sequence = estimate_pending_ ? soil_sequence_ : soil_sequence_ - 1;
  table_due_ = false;
  if (tabulator_) {
    tabulator_->request(std::move(r));
    return;
  }
  const auto t0 = std::chrono::steady_clock::now();
  build_table(r, feed_forward_grid(*config_), &ff_inputs_->table());
  ff_table_build_s_ = seconds_since(t0);
}

void EstimationLoop::update_feed_forward_inputs(double now_s) {
  for (std::size_t w = 0; w < config_->wheels.num_wheels; ++w) {
    bool from_config = false;
    ff_inputs_->set_load_N(w, inputs_->wheel_load_N(w, now_s, &from_config));
  }
}

bool EstimationLoop::set_target_slip(const command_t& c) {
  // Live, the fast path's thread has applied it already (its own LCM
  // subscription); this sets the same values again and counts a refusal.
  return apply_target_slip(c, config_->wheels.num_wheels, ff_inputs_.get());
}

std::int32_t EstimationLoop::terrain_class_number(const std::string& id) const {
  if (!library_) return -1;
  const auto& classes = library_->classes();
  for (std::size_t i = 0; i < classes.size(); ++i) {
    if (classes[i].id == id) return classes[i].number;
  }
  return -1;
}

void EstimationLoop::publish_estimate(double now_s) {
  EstimateContext c;
  c.estimate = &estimator_.estimate();
  c.free = &estimator_.free();
  c.terrain = &terrain_;
  c.terrain_class_id = terrain_class_number(terrain_.id);
  std::int32_t q = 0;
  if (inputs_->stale_inputs(now_s) != 0 || any_wheel_stale()) q |= soil_estimate_t::QUALITY_STALE_INPUT;
  if (reset_flag_) q |= soil_estimate_t::QUALITY_RESET;
  c.hold_converged = inputs_->distance_travelled_m() - change_at_distance_m_ < wheelbase_m_;
  c.disagreeing_wheels = residuals_.disagreeing_wheels(config_->wheels.num_wheels);
  if (c.disagreeing_wheels != 0) q |= soil_estimate_t::QUALITY_WHEEL_DISAGREES;
  c.extra_quality_flags = q;
  int used = 0;
  for (std::size_t w = 0; w < config_->wheels.num_wheels; ++w) used += wheel_fused_[w] && !stale_[w] ? 1 : 0;
  c.wheels_used = used;
  c.residual_rms_Nm = residuals_.rms_Nm(config_->wheels.num_wheels);
  c.newest_sample_s = solved_newest_sample_s_;
  sink_->publish(make_soil_estimate(c, soil_sequence_++, now_s));
  last_estimate_pub_s_ = now_s;
  estimate_pending_ = false;
  reset_flag_ = false;
}

std::int8_t EstimationLoop::estimator_status() const {
  const estimator::OnlineEstimate& e = estimator_.estimate();
  if (!e.valid) return health_t::ESTIMATOR_IDLE;
  if (e.trusted()) return health_t::ESTIMATOR_CONVERGED;
  if (e.converged && !e.residual_consistent) return health_t::ESTIMATOR_DIVERGED;
  return health_t::ESTIMATOR_RUNNING;
}

bool EstimationLoop::any_wheel_stale() const {
  return std::any_of(stale_.begin(), stale_.begin() + static_cast<std::ptrdiff_t>(config_->wheels.num_wheels),
                     [](bool s) { return s; });
}

void EstimationLoop::update_frame_rates(double now_s, const CanStats& can) {
  const double dt_s = now_s - last_health_pub_s_;
  for (std::size_t w = 0; w < config_->wheels.num_wheels; ++w) {
    const std::uint64_t frames = can.wheel_frames[w] - frames_at_last_health_[w];
    // Over the frames' own stamps, from the newest at the last message to the
    // newest now: a reader that fell behind (its frames waiting in the
    // socket) does not look like loss.  No frames at all is a rate of 0.
    const double stamped_s = stamp_at_last_health_ns_[w] == 0
                                 ? 0.0
                                 : static_cast<double>(can.last_frame_ns[w] - stamp_at_last_health_ns_[w]) * 1e-9;
    if (health_sequence_ == 0 || !(dt_s > 0.0)) {
      frame_rate_hz_[w] = -1.0;  // no interval yet: not known
    } else if (frames == 0) {
      frame_rate_hz_[w] = 0.0;
    } else {
      frame_rate_hz_[w] = static_cast<double>(frames) / (stamped_s > 0.0 ? stamped_s : dt_s);
    }
    frames_at_last_health_[w] = can.wheel_frames[w];
    stamp_at_last_health_ns_[w] = can.last_frame_ns[w];
  }
}

void EstimationLoop::publish_health(double now_s, const CanStats& can) {
  update_frame_rates(now_s, can);
  HealthContext c;
  c.can = &can;
  c.counters = &counters_;
  c.num_wheels = config_->wheels.num_wheels;
  c.now_s = now_s;
  c.wheel_stale_s = config_->timeouts.wheel_stale_s;
  c.stale_inputs = inputs_->stale_inputs(now_s);
  c.estimator_status = estimator_status();
  c.estimator_last_error = last_error_;
  c.estimator_step_time_s = step_time_s_;
  c.cpu_load = cpu_load_;
  c.bus_open = bus_open_;
  c.stale_events = &stale_events_;
  c.frame_rate_hz = &frame_rate_hz_;
  c.expected_frame_rate_hz = config_->can.expected_frame_rate_hz;
  sink_->publish(make_health(c, health_sequence_++));
  last_health_pub_s_ = now_s;
}

bool EstimationLoop::restart_from_class(std::int32_t class_number, double confidence) {
  if (!library_ || !(confidence > 0.0 && confidence <= 1.0)) return false;
  for (const estimator::SoilClass& c : library_->classes()) {
    if (c.number != class_number) continue;
    estimator::Prior prior = estimator::class_prior(c, config_->free, config_->prior);
    // Confidence scales the prior's information: sigma / sqrt(confidence).
    for (double& s : prior.std_si) s /= std::sqrt(confidence);
    return estimator_.init(config_->model, config_->free, prior, config_->noise, config_->online);
  }
  return false;
}

void EstimationLoop::on_command(const command_t& c) {
  if (c.command == command_t::COMMAND_SET_TARGET_SLIP) {  // the estimate stays as it is
    if (!set_target_slip(c)) ++refused_inputs_;
    return;
  }
  bool ok = false;
  if (c.command == command_t::COMMAND_RESET) {
    estimator_.reset();
    ok = true;
  } else if (c.command == command_t::COMMAND_SET_PRIOR_CLASS) {
    ok = restart_from_class(c.prior_class_id, c.prior_confidence);
  }
  if (!ok) {
    ++refused_inputs_;
    return;
  }
  window_restarted();
  trailing_restart_at_m_ = std::numeric_limits<double>::infinity();  // the window is empty
  for (SampleAverager& a : averagers_) a.clear();
  terrain_ = estimator::Classification{};
}

}  // namespace wtim::node
