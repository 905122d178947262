// The pipeline's bookkeeping: every frame and sample accounted for, publish
// rates, and the watchdog.  See pipeline.h.
#include "pipeline.h"

#include <map>

namespace wtim::node {
namespace {

using test::Pipeline;

TEST(Pipeline, AWheelOutOfPhaseWithTheGroundSpeedGetsTheSpeedOfItsOwnTime) {
  // Ground speed at 100 Hz, speeding up at 1 m/s^2; wheel 0's frames come
  // 8 ms after each message (as wheel r2 on the MuJoCo rover), its hinge at
  // the speed of slip 0.2 at every instant.  Built on arrival it would read
  // the speed 8 ms old (slip 0.25, measured); held until the next
  // message, it reads the speed between the two (RobotInputs interpolates).
  NodeConfig config = test::sim_config();
  test::Recorder out;
  EstimationLoop loop;
  std::string error;
  ASSERT_TRUE(loop.init(config, &out, &error)) << error;
  const double r = config.model.params.radius_m();
  constexpr double kSlip = 0.2, kAccel = 1.0, kPhase_s = 0.008, kPeriod_s = 0.01;
  // Unix times near 1.7e9 s resolve 0.24 us in a double, and utime is whole
  // us: the interpolated speed is that exact in time (holding was 0.05 off).
  constexpr double kSlipTol = 1e-5;
  const auto speed = [&](double t_s) { return 0.1 + kAccel * (t_s - test::kStart_s); };
  for (int k = 0; k <= 100; ++k) {  // the last message releases the last measurement
    const double t_msg = test::kStart_s + k * kPeriod_s;
    ground_speed_t g{};
    g.utime = s_to_utime(t_msg);
    g.source = ground_speed_t::SOURCE_VEHICLE;
    g.v_x_m_s = speed(t_msg);
    loop.inputs().on_ground_speed(g);
    if (k == 100) break;
    drivers::WheelMeasurement m;
    m.wheel_index = 0;
    m.time_s = t_msg + kPhase_s;
    m.wheel_speed_rad_s = speed(m.time_s) / (r * (1.0 - kSlip));
    m.wheel_torque_Nm = 1.0;
    loop.on_measurement(m);
    loop.tick(m.time_s, CanStats{});
  }
  loop.tick(test::kStart_s + 1.0, CanStats{});
  int checked = 0;
  for (const wheel_state_t& w : out.wheel_states) {
    if (w.wheel_index != 0 || (w.flags & wheel_state_t::FLAG_MISALIGNED)) continue;
    EXPECT_NEAR(w.slip, kSlip, kSlipTol) << "at " << w.sample_utime;
    ++checked;
  }
  EXPECT_GE(checked, 8) << "block means of 0.1 s over 1 s";
}

TEST(Pipeline, TheWheelStatesResidualIsNormalisedByTheSigmaTheFitWeighsItWith) {
  // The built-in rover with its noise: once there is an estimate, each used
  // sample's torque residual is divided by its sigma (the torque's with the
  // inputs' noise), so the normalised residuals are of order one; before,
  // they were all 0.
  Pipeline p(test::sim_config(), /*noise=*/true);
  p.run(10.0);
  ASSERT_FALSE(p.out.estimates.empty());
  const std::int64_t first_estimate_us = p.out.estimates.front().utime;
  double sum_sq = 0.0;
  int n = 0, zero = 0;
  for (const wheel_state_t& w : p.out.wheel_states) {
    constexpr std::int32_t kUnused = wheel_state_t::FLAG_STALE | wheel_state_t::FLAG_MISALIGNED |
                                     wheel_state_t::FLAG_NOT_IN_CONTACT | wheel_state_t::FLAG_MODEL_FAILED;
    if (w.utime <= first_estimate_us || (w.flags & kUnused) != 0) continue;
    ++n;
    zero += w.normalized_residual == 0.0 ? 1 : 0;
    sum_sq += w.normalized_residual * w.normalized_residual;
    EXPECT_TRUE(std::isfinite(w.normalized_residual));
  }
  ASSERT_GT(n, 100);
  EXPECT_EQ(zero, 0);
  const double rms = std::sqrt(sum_sq / n);
  std::printf("%d wheel states after the first estimate: RMS normalised residual %.2f\n", n, rms);
  constexpr double kRmsLow = 0.5, kRmsHigh = 2.0;  // the plant's noise as stated, a converging estimate
  EXPECT_GT(rms, kRmsLow);
  EXPECT_LT(rms, kRmsHigh);
}

TEST(Pipeline, EveryFrameAndSampleIsAccountedFor) {
  Pipeline p(test::sim_config(), /*noise=*/true);
  p.run(5.0);
  const CanStats& s = p.front_end->stats();
  EXPECT_EQ(s.frames_received, p.plant.counters().frames_sent);
  EXPECT_EQ(s.frames_received, s.frames_accepted + s.rejected.total() + s.error_frames);
  EXPECT_EQ(s.rejected.total(), 0u);
  // Wheel states: one per estimator sample and per unusable sample, sequence
  // numbers without gaps per wheel.
  const NodeCounters& counted = p.loop.counters();
  std::uint64_t unusable = 0;
  for (const wheel_state_t& w : p.out.wheel_states) {
    unusable += (w.flags & (wheel_state_t::FLAG_STALE | wheel_state_t::FLAG_MISALIGNED)) != 0 ? 1 : 0;
  }
  EXPECT_GE(unusable, std::max(counted.misaligned_samples, counted.stale_samples));
  EXPECT_EQ(p.out.wheel_states.size(), counted.samples_used + counted.gate_rejects + unusable);
  std::map<int, std::int64_t> next;
  for (const wheel_state_t& w : p.out.wheel_states) EXPECT_EQ(w.sequence, next[w.wheel_index]++);
  const NodeCounters& c = p.loop.counters();
  const std::uint64_t usable = s.measurements - c.misaligned_samples - c.stale_samples;
  EXPECT_GT(usable, 0u);
  // Each usable sample went into a block of 100 Hz / sample_rate_hz; each
  // block was used or gated.  Only the open block of each wheel is pending.
  const double per_block = p.plant_config.rates.encoder_hz / p.config.sample_rate_hz;
  EXPECT_NEAR(static_cast<double>(c.samples_used + c.gate_rejects), static_cast<double>(usable) / per_block,
              static_cast<double>(p.config.wheels.num_wheels));
  for (std::size_t i = 1; i < p.out.estimates.size(); ++i) {
    EXPECT_EQ(p.out.estimates[i].sequence, p.out.estimates[i - 1].sequence + 1);
  }
  p.loop.flush(p.now_s(), s);
  const health_t& h = p.out.healths.back();
  EXPECT_EQ(h.can_frames_received, static_cast<std::int64_t>(s.frames_received));
  EXPECT_EQ(h.can_measurements, static_cast<std::int64_t>(s.measurements));
  EXPECT_EQ(h.samples_used, static_cast<std::int64_t>(c.samples_used));
}

TEST(Pipeline, PublishRatesFollowTheConfig) {
  Pipeline p(test::sim_config(), /*noise=*/true);
  constexpr double kDuration_s = 20.0;
  p.run(kDuration_s);
  const auto at_most = [&](std::size_t n, double hz) { EXPECT_LE(n, static_cast<std::size_t>(hz * kDuration_s) + 1); };
  at_most(p.out.estimates.size(), p.config.rates.soil_estimate_hz);
  // The fast path (traction_ff_hz = 0): one WTIM_TRACTION_FF per raw sample once a table exists.
  ASSERT_EQ(p.config.rates.traction_ff_hz, 0.0);
  EXPECT_EQ(p.out.feed_forwards.size(), p.loop.feed_forward_path().messages());
  EXPECT_EQ(p.loop.feed_forward_path().messages() + p.loop.feed_forward_path().without_table(),
            p.front_end->stats().measurements);
  EXPECT_NEAR(static_cast<double>(p.out.healths.size()), p.config.rates.health_hz * kDuration_s, 1.0);
  ASSERT_FALSE(p.out.feed_forwards.empty());
  const traction_ff_t& ff = p.out.feed_forwards.back();
  for (int w = 0; w < ff.num_wheels; ++w) {
    EXPECT_TRUE(ff.valid[w]);
    EXPECT_GT(ff.optimal_slip[w], p.config.feed_forward.slip_from);
    EXPECT_GT(ff.max_drawbar_pull_N[w], 0.0);
    EXPECT_GT(ff.torque_for_target_slip_Nm[w], 0.0);
  }
  // The heavier rear wheels pull harder at their optimum.
  EXPECT_GT(ff.max_drawbar_pull_N[2], ff.max_drawbar_pull_N[0]);
}

TEST(Pipeline, AClockedFeedForwardKeepsItsRate) {
  Pipeline p(test::config_from_text(test::sim_config_text_with("traction_ff_hz = 0.0", "traction_ff_hz = 5.0")), true);
  constexpr double kDuration_s = 20.0;
  p.run(kDuration_s);
  EXPECT_LE(p.out.feed_forwards.size(), static_cast<std::size_t>(5.0 * kDuration_s) + 1);
  EXPECT_GT(p.out.feed_forwards.size(), static_cast<std::size_t>(5.0 * kDuration_s / 2));
}

TEST(Pipeline, ASilentWheelIsFlaggedAndItsReturnIsHeldOff) {
  // Health at 20 Hz, so that one falls inside the outage.
  Pipeline p(test::config_from_text(test::sim_config_text_with("health_hz = 2.0", "health_hz = 20.0")), false);
  p.run(2.0);
  const double reboot_s = p.now_s() + 0.5, down_s = 0.5;
  p.plant.reboot(1, reboot_s, down_s);
  const std::size_t states_before = p.out.wheel_states.size(), health_before = p.out.healths.size();
  p.run(3.0);
  const double stale_s = p.config.timeouts.wheel_stale_s;
  bool flagged_in_health = false;
  for (std::size_t i = health_before; i < p.out.healths.size(); ++i) {
    const health_t& h = p.out.healths[i];
    const double t = utime_to_s(h.utime);
    if (t > reboot_s + stale_s && t < reboot_s + down_s) flagged_in_health |= h.wheel_stale[1] != 0;
    EXPECT_FALSE(h.wheel_stale[0]) << "a healthy wheel is never flagged";
  }
  EXPECT_TRUE(flagged_in_health);
  // After the drive returns (and reports closed loop again), its samples stay
  // unused for one more timeout, then are used again.
  int held_off = 0, used_after = 0;
  for (std::size_t i = states_before; i < p.out.wheel_states.size(); ++i) {
    const wheel_state_t& w = p.out.wheel_states[i];
    if (w.wheel_index != 1 || utime_to_s(w.sample_utime) < reboot_s + down_s) continue;
    if (w.flags & wheel_state_t::FLAG_STALE) {
      ++held_off;
    } else {
      ++used_after;
    }
  }
  EXPECT_GT(held_off, 0);
  EXPECT_GT(used_after, 0);
  EXPECT_GT(p.loop.counters().stale_samples, 0u);
  // The fault stays on record after it is over: one watchdog trip, one
  // drive that left closed-loop control, on wheel 1 only.
  const health_t& last = p.out.healths.back();
  EXPECT_EQ(last.wheel_stale_events[1], 1);
  EXPECT_EQ(last.wheel_drive_resets[1], 1);
  EXPECT_EQ(last.wheel_stale_events[0], 0);
  EXPECT_EQ(last.wheel_drive_resets[0], 0);
  // And by the frames' own stamps: one silence longer than the timeout.
  EXPECT_EQ(last.wheel_frame_gaps[1], 1);
  EXPECT_EQ(last.wheel_frame_gaps[0], 0);
}

TEST(Pipeline, EveryEstimateCountsTheWheelsFusedIntoIt) {
  // The first estimate too: the wheels whose samples its window holds, not
  // those with a residual against an earlier estimate (there is none).
  Pipeline p(test::sim_config(), false);
  p.run(4.0);
  ASSERT_FALSE(p.out.estimates.empty());
  for (const soil_estimate_t& e : p.out.estimates) {
    EXPECT_EQ(e.wheels_used, static_cast<int>(p.config.wheels.num_wheels)) << "estimate " << e.sequence;
  }
}

TEST(Pipeline, EstimatesWhileAWheelIsStaleAreFlagged) {
  Pipeline p(test::sim_config(), false);
  p.run(6.0);
  const double reboot_s = p.now_s(), down_s = 1.0;
  p.plant.reboot(0, reboot_s, down_s);
  const std::size_t before = p.out.estimates.size();
  p.run(6.0);
  const double stale_s = p.config.timeouts.wheel_stale_s;
  int flagged_during = 0, unflagged_during = 0, unflagged_after = 0;
  for (std::size_t i = before; i < p.out.estimates.size(); ++i) {
    const soil_estimate_t& e = p.out.estimates[i];
    const double t = utime_to_s(e.utime);
    const bool flagged = (e.quality_flags & soil_estimate_t::QUALITY_STALE_INPUT) != 0;
    if (t > reboot_s + stale_s + test::kStep_s && t < reboot_s + down_s) (flagged ? flagged_during : unflagged_during) += 1;
    if (t > reboot_s + down_s + p.plant_config.reboot_idle_s + 3.0 * stale_s && !flagged) ++unflagged_after;
  }
  EXPECT_GT(flagged_during, 0) << "no estimate was published during the outage";
  EXPECT_EQ(unflagged_during, 0);
  EXPECT_GT(unflagged_after, 0) << "the flag outlived the fault";
}

TEST(Pipeline, ASampleTheNodeCannotUseGoesOutWithoutAPrediction) {
  // Stale while its drive reboots: each raw sample is reported, with its
  // flag, no prediction and no model failure (no solve per raw sample).
  Pipeline p(test::sim_config(), false);
  p.run(6.0);
  p.plant.reboot(0, p.now_s(), 1.0);
  const std::size_t before = p.out.wheel_states.size();
  p.run(3.0);
  int stale = 0;
  for (std::size_t i = before; i < p.out.wheel_states.size(); ++i) {
    const wheel_state_t& w = p.out.wheel_states[i];
    if ((w.flags & wheel_state_t::FLAG_STALE) == 0) continue;
    ++stale;
    EXPECT_EQ(w.flags & wheel_state_t::FLAG_MODEL_FAILED, 0) << "sample " << w.sequence;
    EXPECT_EQ(w.predicted_torque_Nm, 0.0);
    EXPECT_EQ(w.torque_residual_Nm, 0.0);
  }
  EXPECT_GT(stale, 10);
}

/// Frames per second each of the plant's drives sends.
double plant_frame_rate_hz(const plant::MessageRates& r) {
  return r.encoder_hz + r.iq_hz + r.heartbeat_hz + r.torques_hz + r.bus_voltage_hz;
}

TEST(Pipeline, HealthReportsEachWheelsFrameRateAndLoss) {
  NodeConfig config = test::config_from_text(test::sim_config_text_with("health_hz = 2.0", "health_hz = 1.0"));
  Pipeline probe(config, false);
  const double expected_hz = plant_frame_rate_hz(probe.plant_config.rates);
  config.can.expected_frame_rate_hz = expected_hz;
  Pipeline p(config, false);
  constexpr int kLoseEvery = 5;  // of wheel 0's frames: a loss of 0.2
  constexpr double kLoss = 1.0 / kLoseEvery;
  const std::uint8_t node0 = p.config.wheels.wheels[0].node_id;
  int n0 = 0;
  p.lose = [&](const drivers::CanFrame& f) { return drivers::odrive::node_of(f.id) == node0 && ++n0 % kLoseEvery == 0; };
  p.run(5.0);
  ASSERT_GE(p.out.healths.size(), 3u);
  EXPECT_EQ(p.out.healths.front().wheel_frame_loss[0], -1.0) << "the first message has no interval";
  // One health period holds expected_hz frames; a frame either side of its edges.
  const double tol_hz = 2.0 / (1.0 / p.config.rates.health_hz);
  for (std::size_t i = 1; i < p.out.healths.size(); ++i) {
    const health_t& h = p.out.healths[i];
    EXPECT_NEAR(h.wheel_frame_rate_hz[0], (1.0 - kLoss) * expected_hz, tol_hz) << i;
    EXPECT_NEAR(h.wheel_frame_loss[0], kLoss, tol_hz / expected_hz) << i;
    for (std::size_t w = 1; w < p.config.wheels.num_wheels; ++w) {
      EXPECT_NEAR(h.wheel_frame_rate_hz[w], expected_hz, tol_hz) << i << " wheel " << w;
      EXPECT_NEAR(h.wheel_frame_loss[w], 0.0, tol_hz / expected_hz) << i << " wheel " << w;
    }
  }
}

TEST(FrameLoss, IsAFractionOfTheExpectedRateOrUnknown) {
  EXPECT_DOUBLE_EQ(frame_loss(80.0, 100.0), 0.2);
  EXPECT_DOUBLE_EQ(frame_loss(120.0, 100.0), 0.0) << "a burst after a stall is not negative loss";
  EXPECT_DOUBLE_EQ(frame_loss(0.0, 100.0), 1.0);
  EXPECT_DOUBLE_EQ(frame_loss(80.0, 0.0), -1.0) << "no expected rate configured";
  EXPECT_DOUBLE_EQ(frame_loss(-1.0, 100.0), -1.0) << "no rate yet";
}

}  // namespace
}  // namespace wtim::node
