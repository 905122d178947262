#include "wtim/plant/wheel_plant.h"

#include <cmath>
#include <sstream>

#include "wtim/drivers/little_endian.hpp"
#include "wtim/plant/drivetrain_inverse.h"

namespace wtim::plant {

namespace odrive = drivers::odrive;

namespace {

constexpr double kSecondsToNanoseconds = 1e9;
constexpr std::size_t kSecondFloatByte = 4;

/// Every phase must carry every wheel's load across the sweep: found here,
/// at init, rather than as failures in the run.
bool check_loads(const PlantConfig& c, const std::vector<TruthPhase>& schedule, std::string* error) {
  const double slips[] = {c.drive.slip_min, 0.5 * (c.drive.slip_min + c.drive.slip_max), c.drive.slip_max};
  for (const TruthPhase& phase : schedule) {
    for (std::size_t i = 0; i < c.wheels.size(); ++i) {
      for (const double slip : slips) {
        WheelMotion motion;
        motion.slip = slip;
        motion.slip_angle_rad = c.drive.slip_angle_rad;
        SoilContact contact;
        const Status st = soil_contact(phase.model, c.wheels[i].load_N, motion, 0.0, &contact);
        if (st.ok()) continue;
        std::ostringstream os;
        os << "phase '" << phase.name << "': key 'plant.wheels[" << i << "].load_N' = " << c.wheels[i].load_N
           << " at slip " << slip << ": " << status_name(st.code) << " (" << st.field << " = " << st.value << " "
           << st.reason << ")";
        *error = os.str();
        return false;
      }
    }
  }
  return true;
}

bool served(odrive::Command command) {
  switch (command) {
    case odrive::Command::kHeartbeat:
    case odrive::Command::kGetEncoderEstimates:
    case odrive::Command::kGetIq:
    case odrive::Command::kGetTorques:
    case odrive::Command::kGetBusVoltageCurrent:
      return true;
    case odrive::Command::kSetInputVel:
      return false;
  }
  return false;
}

}  // namespace

bool WheelPlant::init(const PlantConfig& config, std::string* error) {
  if (!validate(config, error)) return false;
  std::vector<TruthPhase> schedule = effective_schedule(config);
  if (!check_loads(config, schedule, error)) return false;
  config_ = config;
  schedule_ = std::move(schedule);
  num_wheels_ = config.wheels.size();
  for (std::size_t i = 0; i < kMaxPlantWheels; ++i) {
    slots_[i] = Slot{};
    if (i < num_wheels_) slots_[i].wheel = config.wheels[i];
  }
  rng_.seed(config.seed);
  normal_.reset();
  inputs_ = RobotInputs{};
  counters_ = PlantCounters{};
  started_ = false;
  lifted_ = false;
  return true;
}

void WheelPlant::start(double time_s) {
  started_ = true;
  start_s_ = time_s;
  last_s_ = time_s;
  for (std::size_t i = 0; i < num_wheels_; ++i) slots_[i].schedule.start(config_.rates, time_s, i, num_wheels_);
}

void WheelPlant::step(double time_s, FrameSink& sink) {
  if (!std::isfinite(time_s) || (started_ && time_s < last_s_)) {
    ++counters_.rejected_calls;
    return;
  }
  if (!started_) start(time_s);
  std::size_t wheel = 0;
  Cyclic message = Cyclic::kHeartbeat;
  while (next_due(time_s, &wheel, &message)) {
    send_cyclic(wheel, message, slots_[wheel].schedule.due_s(message), sink);
    slots_[wheel].schedule.advance(message);
  }
  for (std::size_t i = 0; i < num_wheels_; ++i) advance(i, time_s);
  update_inputs(time_s);
  last_s_ = time_s;
}

bool WheelPlant::next_due(double time_s, std::size_t* wheel, Cyclic* message) const {
  double earliest = std::numeric_limits<double>::infinity();
  for (std::size_t w = 0; w < num_wheels_; ++w) {
    for (std::size_t m = 0; m < kNumCyclic; ++m) {
      const double due = slots_[w].schedule.due_s(static_cast<Cyclic>(m));
      if (due <= time_s && due < earliest) {  // ties: lower wheel, then lower message, first
        earliest = due;
        *wheel = w;
        *message = static_cast<Cyclic>(m);
      }
    }
  }
  return std::isfinite(earliest);
}

void WheelPlant::send_cyclic(std::size_t wheel, Cyclic message, double time_s, FrameSink& sink) {
  Slot& slot = slots_[wheel];
  if (is_down(slot, time_s)) {
    ++counters_.suppressed_while_down;
    return;
  }
  advance(wheel, time_s);
  sink.send(encode(slot, command_of(message), time_s));
  ++counters_.frames_sent;
  ++counters_.cyclic[static_cast<std::size_t>(message)];
}

bool WheelPlant::is_down(const Slot& slot, double time_s) const {
  return time_s >= slot.down_from_s && time_s < slot.down_until_s;
}

void WheelPlant::advance(std::size_t wheel, double time_s) {
  Slot& slot = slots_[wheel];
  if (slot.has_truth && time_s <= slot.truth.time_s) return;
  const double dt_s = slot.has_truth ? time_s - slot.truth.time_s : 0.0;
  if (lifted_) {
    advance_lifted(slot, dt_s, time_s);
  } else {
    advance_on_soil(slot, dt_s, time_s);
  }
  slot.truth.time_s = time_s;
  slot.has_truth = true;
  if (slot.reset_pending && time_s >= slot.down_until_s) {
    // The controller boots with its position estimate at 0.
    slot.truth.position_rev = rev_per_s(slot.truth.motor_speed_rad_s) * (time_s - slot.down_until_s);
    slot.reset_pending = false;
  }
  const bool idle = time_s >= slot.down_from_s && time_s < slot.idle_until_s;
  slot.truth.axis_state = idle ? kAxisStateIdle : kAxisStateClosedLoop;
}

void WheelPlant::advance_on_soil(Slot& slot, double dt_s, double time_s) {
  const double t_s = time_s - start_s_;
  const int phase = phase_at(t_s);
  const ModelConfig& model = schedule_[static_cast<std::size_t>(phase)].model;
  const WheelMotion motion =
      wheel_motion(config_.drive, slot.wheel.sweep_phase, model.params.radius_m(), model.options.slip_definition, t_s);
  const bool due = !(t_s - slot.contact_t_s < config_.contact_period_s) || phase != slot.contact_phase;
  Status st = slot.truth.status;
  if (due) {
    SoilContact contact;
    st = soil_contact(model, slot.wheel.load_N, motion, slot.truth.sinkage_m, &contact);
    if (st.ok()) {
      slot.last_good = contact;
    } else {
      ++counters_.truth_failures;
    }
    slot.contact_t_s = t_s;
    slot.contact_phase = phase;
  }
  const double previous_motor_rad_s = slot.truth.motor_speed_rad_s;
  WheelTruth& t = slot.truth;
  t.slip = motion.slip;
  t.slip_angle_rad = motion.slip_angle_rad;
  t.load_N = slot.wheel.load_N;
  t.v_x_m_s = motion.v_x_m_s;
  t.v_y_m_s = motion.v_y_m_s;
  t.wheel_speed_rad_s = motion.wheel_speed_rad_s;
  t.phase = phase;
  t.lifted = false;
  t.status = st;
  finish_truth(slot, slot.last_good);
  t.position_rev += rev_per_s(0.5 * (previous_motor_rad_s + t.motor_speed_rad_s)) * dt_s;
}

void WheelPlant::advance_lifted(Slot& slot, double dt_s, double time_s) {
  // First order: omega_m' = (command - omega_m) / tau, integrated exactly.
  const double tau_s = config_.lifted_time_constant_s;
  const double command_rad_s = slot.command_motor_rev_s * drivers::kTwoPi;
  const double previous_rad_s = slot.truth.motor_speed_rad_s;
  const double decay = std::exp(-dt_s / tau_s);
  const double motor_rad_s = command_rad_s + (previous_rad_s - command_rad_s) * decay;
  const int phase = phase_at(time_s - start_s_);
  WheelTruth& t = slot.truth;
  const double position_rev =
      t.position_rev + rev_per_s(command_rad_s * dt_s + (previous_rad_s - command_rad_s) * tau_s * (1.0 - decay));
  t = WheelTruth{};
  t.wheel_speed_rad_s = static_cast<double>(slot.wheel.direction) * motor_rad_s / slot.wheel.drivetrain.gear_ratio;
  t.position_rev = position_rev;
  t.phase = phase;
  t.lifted = true;
  finish_truth(slot, lifted_contact(schedule_[static_cast<std::size_t>(phase)].model, t.wheel_speed_rad_s));
}

void WheelPlant::finish_truth(Slot& slot, const SoilContact& contact) {
  WheelTruth& t = slot.truth;
  t.soil_torque_Nm = contact.soil_torque_Nm;
  t.wheel_torque_Nm = contact.wheel_torque_Nm;
  t.drawbar_N = contact.drawbar_N;
  t.lateral_N = contact.lateral_N;
  t.sinkage_m = contact.sinkage_m;
  const MotorState motor =
      motor_from_wheel(slot.wheel.drivetrain, slot.wheel.direction, t.wheel_speed_rad_s, t.wheel_torque_Nm);
  t.motor_speed_rad_s = motor.speed_rad_s;
  t.motor_torque_Nm = motor.torque_Nm;
  t.motor_current_A = motor.current_A;
}

drivers::CanFrame WheelPlant::encode(const Slot& slot, odrive::Command command, double time_s) {
  const WheelTruth& t = slot.truth;
  const std::uint8_t node = slot.wheel.node_id;
  // An idle axis (after a reboot) drives no current.
  const double current_A = t.axis_state == kAxisStateClosedLoop ? t.motor_current_A : 0.0;
  const double k_t = slot.wheel.drivetrain.torque_constant_Nm_per_A;
  drivers::CanFrame frame;
  switch (command) {
    case odrive::Command::kHeartbeat:
      frame = odrive::encode_heartbeat(node, odrive::Heartbeat{0, t.axis_state, 0, true});
      break;
    case odrive::Command::kGetEncoderEstimates: {
      const double velocity_rev_s = rev_per_s(t.motor_speed_rad_s) + noise(config_.noise.velocity_rev_s);
      frame = odrive::encode_encoder_estimates(
          node, odrive::EncoderEstimates{static_cast<float>(t.position_rev), static_cast<float>(velocity_rev_s)});
      break;
    }
    case odrive::Command::kGetIq: {
      const double measured_A = current_A + noise(config_.noise.current_A);
      frame = odrive::encode_iq(node, odrive::Iq{static_cast<float>(current_A), static_cast<float>(measured_A)});
      break;
    }
    case odrive::Command::kGetTorques: {
      const double estimate_Nm = k_t * (current_A + noise(config_.noise.current_A));
      frame = odrive::encode_torques(
          node, odrive::Torques{static_cast<float>(k_t * current_A), static_cast<float>(estimate_Nm)});
      break;
    }
    case odrive::Command::kGetBusVoltageCurrent: {
      // Mechanical power over the bus voltage: the drive's own losses are not modelled.
      const double bus_A = k_t * current_A * t.motor_speed_rad_s / config_.bus_voltage_V;
      frame = odrive::encode_bus_voltage_current(
          node, odrive::BusVoltageCurrent{static_cast<float>(config_.bus_voltage_V), static_cast<float>(bus_A)});
      break;
    }
    case odrive::Command::kSetInputVel:
      break;
  }
  frame.timestamp_ns = std::llround(time_s * kSecondsToNanoseconds);
  frame.timestamp_source = drivers::TimestampSource::kUserspace;
  return frame;
}

int WheelPlant::phase_at(double t_s) const {
  int phase = 0;
  for (std::size_t i = 1; i < schedule_.size(); ++i) {
    if (schedule_[i].start_s <= t_s) phase = static_cast<int>(i);
  }
  return phase;
}

int WheelPlant::slot_of_node(std::uint8_t node_id) const {
  for (std::size_t i = 0; i < num_wheels_; ++i) {
    if (slots_[i].wheel.node_id == node_id) return static_cast<int>(i);
  }
  return -1;
}

void WheelPlant::on_frame(const drivers::CanFrame& frame, double time_s, FrameSink& sink) {
  if (frame.error || frame.fd || frame.extended) {
    ++counters_.ignored_frames;
    return;
  }
  const int index = slot_of_node(odrive::node_of(frame.id));
  if (index < 0) {
    ++counters_.foreign_frames;
    return;
  }
  Slot& slot = slots_[static_cast<std::size_t>(index)];
  if (is_down(slot, time_s)) {
    ++counters_.frames_while_down;
    return;
  }
  const auto command = static_cast<odrive::Command>(odrive::command_of(frame.id));
  if (frame.remote) {
    if (!served(command)) {
      ++counters_.rtr_unanswered;
      return;
    }
    sink.send(encode(slot, command, time_s));
    ++counters_.rtr_replies;
    ++counters_.frames_sent;
    return;
  }
  on_data_frame(frame, slot);
}

void WheelPlant::on_data_frame(const drivers::CanFrame& frame, Slot& slot) {
  if (static_cast<odrive::Command>(odrive::command_of(frame.id)) != odrive::Command::kSetInputVel) {
    ++counters_.ignored_frames;
    return;
  }
  const float velocity_rev_s = drivers::load_f32_le(&frame.data[0]);
  const float torque_ff_Nm = drivers::load_f32_le(&frame.data[kSecondFloatByte]);
  if (frame.len != odrive::kPayloadBytes || !std::isfinite(velocity_rev_s) || !std::isfinite(torque_ff_Nm)) {
    ++counters_.rejected_commands;
    return;
  }
  slot.command_motor_rev_s = velocity_rev_s;
  ++counters_.velocity_commands;
}

void WheelPlant::set_lifted(bool lifted) { lifted_ = lifted; }

void WheelPlant::reboot(std::size_t wheel, double time_s, double down_s) {
  if (wheel >= num_wheels_ || !std::isfinite(time_s) || !(std::isfinite(down_s) && down_s >= 0.0)) {
    ++counters_.rejected_calls;
    return;
  }
  Slot& slot = slots_[wheel];
  slot.down_from_s = time_s;
  slot.down_until_s = time_s + down_s;
  slot.idle_until_s = slot.down_until_s + config_.reboot_idle_s;
  slot.reset_pending = true;
  slot.command_motor_rev_s = 0.0;  // a controller boots with no input
  ++counters_.reboots;
}

double WheelPlant::noise(double sigma) { return sigma > 0.0 ? sigma * normal_(rng_) : 0.0; }

void WheelPlant::update_inputs(double time_s) {
  const SensorNoise& n = config_.noise;
  RobotInputs& in = inputs_;
  const double v_m_s = lifted_ ? 0.0 : config_.drive.ground_speed_m_s;
  in.time_s = time_s;
  in.v_x_m_s = v_m_s * std::cos(config_.drive.slip_angle_rad) + noise(n.ground_speed_m_s);
  in.v_y_m_s = -v_m_s * std::sin(config_.drive.slip_angle_rad) + noise(n.ground_speed_m_s);
  in.ground_speed_m_s = std::hypot(in.v_x_m_s, in.v_y_m_s);
  in.speed_sigma_m_s = n.ground_speed_m_s;
  in.drawbar_sigma_N = n.drawbar_N;
  in.sinkage_sigma_m = n.sinkage_m;
  in.num_wheels = num_wheels_;
  for (std::size_t i = 0; i < num_wheels_; ++i) {
    const WheelTruth& t = slots_[i].truth;
    WheelInputs& w = in.wheels[i];
    w.v_x_m_s = t.v_x_m_s + noise(n.ground_speed_m_s);
    w.v_y_m_s = t.v_y_m_s + noise(n.ground_speed_m_s);
    w.speed_valid = true;
    w.load_N = t.load_N;
    w.drawbar_valid = config_.sensors.drawbar;
    w.drawbar_N = w.drawbar_valid ? t.drawbar_N + noise(n.drawbar_N) : 0.0;
    w.lateral_N = w.drawbar_valid ? t.lateral_N + noise(n.drawbar_N) : 0.0;
    w.sinkage_valid = config_.sensors.sinkage;
    w.sinkage_m = w.sinkage_valid ? t.sinkage_m + noise(n.sinkage_m) : 0.0;
  }
}

}  // namespace wtim::plant
