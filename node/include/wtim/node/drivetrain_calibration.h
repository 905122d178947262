// wtim-node --calibrate-drivetrain: with the wheels lifted, spin each at a
// few speeds (ODrive Set_Input_Vel), measure the wheel torque the drivetrain
// conversion reports, and fit the loss T = T_c sgn(omega) + b_v omega by
// linear least squares.  The result is the [effects.drivetrain_friction]
// table of the config, so that the estimator does not take gearbox loss for
// soil torque.
#pragma once

#include <array>
#include <atomic>
#include <iosfwd>
#include <vector>

#include "wtim/drivers/wheel_measurement.hpp"
#include "wtim/node/node.h"

namespace wtim::node {

struct CalibrationOptions {
  std::vector<double> wheel_speeds_rad_s = {-6.0, -4.0, -2.0, 2.0, 4.0, 6.0};
  double settle_s = 0.5;   ///< after each speed change, before measuring
  double measure_s = 1.0;  ///< averaging time per speed
  /// --yes: on a robot, start without asking.  Without it the plan is
  /// printed and the sweep starts only when `in` answers "yes".
  bool confirmed = false;
  /// Set (SIGINT, SIGTERM): the sweep stops at once, and the drives are
  /// commanded to zero velocity and idle.
  const std::atomic<bool>* stop = nullptr;
};

/// One point of the speed sweep: mean speed and torque of one wheel.
struct FrictionPoint {
  double wheel_speed_rad_s = 0.0;
  double wheel_torque_Nm = 0.0;
};

struct FrictionFit {
  bool ok = false;
  double coulomb_Nm = 0.0;        ///< T_c
  double viscous_Nm_s = 0.0;      ///< b_v
  double coulomb_sigma_Nm = 0.0;  ///< from the residual scatter
  double viscous_sigma_Nm_s = 0.0;
  double rms_Nm = 0.0;
  int points = 0;
};

/// Least squares of T = T_c sgn(w) + b_v w.  Needs speeds of both signs or
/// two distinct magnitudes; otherwise ok = false.
FrictionFit fit_friction(const std::vector<FrictionPoint>& points);

/// Runs the sweep on `can` (the config's interface, or a simulator, which
/// lifts its own wheels), prints the fit of all wheels as a TOML table to
/// `out`, and each wheel's fit as comments.  On a robot it first prints what
/// it will command and waits for "yes" on `in` (unless confirmed).  However
/// it ends (done, stopped, an error), every drive is commanded zero velocity,
/// then idle (Set_Axis_State).  Returns 0 on a fit; 1 when not confirmed,
/// stopped, or the sweep or the fit failed.
int run_calibration(const NodeConfig& config, const CalibrationOptions& calibration, CanSource& can,
                    std::istream& in, std::ostream& out, std::ostream& err, FrictionFit* pooled = nullptr);

}  // namespace wtim::node
