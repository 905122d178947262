#include "wtim/node/drivetrain_calibration.h"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <istream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <thread>

#include <Eigen/Dense>

#include "wtim/drivers/odrive_can_simple.hpp"
#include "wtim/node/can_reader.h"
#include "wtim/node/can_source.h"

namespace wtim::node {

namespace {

using Points = std::array<std::vector<FrictionPoint>, drivers::kMaxWheels>;

void command_speed(const NodeConfig& config, CanReader* reader, double wheel_speed_rad_s) {
  for (std::size_t w = 0; w < config.wheels.num_wheels; ++w) {
    const drivers::WheelChannel& c = config.wheels.wheels[w];
    // Mirrored motors get the negated command, so that every wheel turns forward.
    const auto motor_rev_s = static_cast<float>(c.direction * wheel_speed_rad_s * c.drivetrain.gear_ratio / drivers::kTwoPi);
    drivers::CanFrame f;
    if (drivers::odrive::encode_set_input_vel(c.node_id, motor_rev_s, 0.0F, f)) reader->send(f);
  }
}

/// Zero velocity, then idle, to every drive; and time for the reader thread
/// to put them on the bus before it is stopped.
void stop_drives(const NodeConfig& config, CanReader* reader) {
  constexpr auto kFlush = std::chrono::milliseconds(100);
  command_speed(config, reader, 0.0);
  for (std::size_t w = 0; w < config.wheels.num_wheels; ++w) {
    drivers::CanFrame f;
    if (drivers::odrive::encode_set_axis_state(config.wheels.wheels[w].node_id, drivers::odrive::kAxisStateIdle, f)) {
      reader->send(f);
    }
  }
  std::this_thread::sleep_for(kFlush);
}

bool stopped(const CalibrationOptions& c) { return c.stop != nullptr && c.stop->load(); }

/// On a robot: what the sweep will command, and a "yes" before it starts.
bool confirm(const NodeConfig& config, const CalibrationOptions& c, std::istream& in, std::ostream& err) {
  if (c.confirmed) return true;
  err << "wtim-node --calibrate-drivetrain will SPIN EVERY WHEEL: the wheels must be off the ground.\n"
      << "  drives (ODrive node ids):";
  for (std::size_t w = 0; w < config.wheels.num_wheels; ++w) err << " " << int(config.wheels.wheels[w].node_id);
  err << "\n  Set_Input_Vel at wheel speeds [rad/s]:";
  for (double s : c.wheel_speeds_rad_s) err << " " << s;
  err << "\n  each for " << c.settle_s + c.measure_s << " s, then 0 and idle (Set_Axis_State).\n"
      << "  The drives' own velocity and current limits apply; the node sets none.\n"
      << "Type yes to start (anything else, or --yes next time): " << std::flush;
  std::string answer;
  std::getline(in, answer);
  if (answer == "yes") return true;
  err << "wtim-node: not confirmed: nothing was sent to the drives\n";
  return false;
}

/// Drains the reader for `seconds`; the means of what arrived, per wheel.
void measure(CanReader* reader, double seconds, bool keep, std::size_t num_wheels, Points* points,
             const CalibrationOptions& c) {
  std::array<double, drivers::kMaxWheels> speed{}, torque{};
  std::array<int, drivers::kMaxWheels> n{};
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  drivers::WheelMeasurement m;
  while (std::chrono::steady_clock::now() < end && !stopped(c)) {
    while (reader->pop(m)) {
      speed[m.wheel_index] += m.wheel_speed_rad_s;
      torque[m.wheel_index] += m.wheel_torque_Nm;
      ++n[m.wheel_index];
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!keep) return;
  for (std::size_t w = 0; w < num_wheels; ++w) {
    if (n[w] > 0) (*points)[w].push_back({speed[w] / n[w], torque[w] / n[w]});
  }
}

void print_fit(const FrictionFit& f, std::ostream& out) {
  out << std::setprecision(4) << "coulomb_Nm = " << f.coulomb_Nm << "    # +- " << f.coulomb_sigma_Nm
      << "\nviscous_Nm_s = " << f.viscous_Nm_s << "  # +- " << f.viscous_sigma_Nm_s << "\n";
}

}  // namespace

FrictionFit fit_friction(const std::vector<FrictionPoint>& points) {
  FrictionFit fit;
  const auto n = static_cast<Eigen::Index>(points.size());
  if (n < 2) return fit;
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double w = points[static_cast<std::size_t>(i)].wheel_speed_rad_s;
    a(i, 0) = w > 0.0 ? 1.0 : (w < 0.0 ? -1.0 : 0.0);
    a(i, 1) = w;
    b(i) = points[static_cast<std::size_t>(i)].wheel_torque_Nm;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 2) return fit;
  const Eigen::Vector2d x = qr.solve(b);
  const Eigen::VectorXd r = a * x - b;
  fit.ok = true;
  fit.coulomb_Nm = x(0);
  fit.viscous_Nm_s = x(1);
  fit.points = static_cast<int>(n);
  fit.rms_Nm = std::sqrt(r.squaredNorm() / static_cast<double>(n));
  if (n > 2) {
    const double s2 = r.squaredNorm() / static_cast<double>(n - 2);
    const Eigen::Matrix2d cov = s2 * (a.transpose() * a).inverse();
    fit.coulomb_sigma_Nm = std::sqrt(cov(0, 0));
    fit.viscous_sigma_Nm_s = std::sqrt(cov(1, 1));
  }
  return fit;
}

int run_calibration(const NodeConfig& config, const CalibrationOptions& calibration, CanSource& can,
                    std::istream& in, std::ostream& out, std::ostream& err, FrictionFit* pooled_out) {
  if (config.can.protocol != Protocol::kOdrive) {
    err << "wtim-node: --calibrate-drivetrain drives the wheels with ODrive Set_Input_Vel; [can] protocol is not "
           "odrive\n";
    return 1;
  }
  // A simulator lifts its own wheels; on a robot the user must have, and says so.
  if (!can.lift_wheels() && !confirm(config, calibration, in, err)) return 1;
  CanReader reader(config, &can.transport());
  if (!reader.start()) {
    err << "wtim-node: cannot start the CAN reader thread\n";
    return 1;
  }
  can.start();
  Points points;
  try {
    for (double speed : calibration.wheel_speeds_rad_s) {
      if (stopped(calibration)) break;
      command_speed(config, &reader, speed);
      measure(&reader, calibration.settle_s, false, config.wheels.num_wheels, &points, calibration);
      measure(&reader, calibration.measure_s, true, config.wheels.num_wheels, &points, calibration);
    }
    command_speed(config, &reader, 0.0);
    measure(&reader, calibration.settle_s, false, config.wheels.num_wheels, &points, calibration);
  } catch (...) {
    stop_drives(config, &reader);  // whatever went wrong, the wheels stop
    can.stop();
    reader.stop();
    throw;
  }
  stop_drives(config, &reader);
  can.stop();
  reader.stop();
  if (stopped(calibration)) {
    err << "wtim-node: --calibrate-drivetrain stopped: every drive was commanded 0 and idle; no fit\n";
    return 1;
  }

  std::vector<FrictionPoint> all;
  out << "# wtim-node --calibrate-drivetrain: lifted wheels at";
  for (double s : calibration.wheel_speeds_rad_s) out << " " << s;
  out << " rad/s; wheel-side loss T = T_c sgn(w) + b_v w\n";
  for (std::size_t w = 0; w < config.wheels.num_wheels; ++w) {
    const FrictionFit f = fit_friction(points[w]);
    out << "# wheel " << w << " (node " << int(config.wheels.wheels[w].node_id) << "): ";
    if (f.ok) {
      out << std::setprecision(4) << "T_c " << f.coulomb_Nm << " N.m, b_v " << f.viscous_Nm_s << " N.m.s, rms "
          << f.rms_Nm << " N.m over " << f.points << " speeds\n";
    } else {
      out << "no fit (" << points[w].size() << " speeds reached it)\n";
    }
    all.insert(all.end(), points[w].begin(), points[w].end());
  }
  const FrictionFit pooled = fit_friction(all);
  if (pooled_out != nullptr) *pooled_out = pooled;
  if (!pooled.ok) {
    err << "wtim-node: --calibrate-drivetrain: no usable speed points: are the drives in closed-loop velocity "
           "control and sending encoder estimates and Iq?\n";
    return 1;
  }
  out << "[effects.drivetrain_friction]\n";
  print_fit(pooled, out);
  return 0;
}

}  // namespace wtim::node
