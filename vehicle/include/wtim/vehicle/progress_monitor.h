// Whether the vehicle still makes way, for the run's summary.json (the
// mobility Monte Carlo of the Python package reads it): the chassis position
// sampled over the run; "stalled" means that over some window the drive
// commanded motion but the chassis advanced, along its heading, less than a
// stated distance (sliding back down a slope is a stall too).  A rover that
// stalls on a slope slides back to where the slope is gentler and may climb
// again: the stall is latched, and the furthest point is where it happened.
#pragma once

#include <deque>

#include <Eigen/Core>

namespace wtim::vehicle {

struct StallRule {
  double window_s = 3.0;        ///< judged over the run's last 3 s
  /// Less than 2 cm in 3 s while driving: under 1 % of the rover's 0.18 m/s
  /// on the level, and above the chassis' rocking on a spinning wheel set.
  double min_progress_m = 0.02;
  double sample_period_s = 0.05;
};

class ProgressMonitor {
 public:
  explicit ProgressMonitor(StallRule rule = {}) : rule_(rule) {}

  /// Each step: the time, the chassis position and its forward axis in the
  /// world frame, and whether any wheel is commanded to turn.
  void record(double t_s, const Eigen::Vector3d& p_W_m, const Eigen::Vector3d& forward_W, bool driving);

  /// True when some window was all driving and the progress along the
  /// heading over it stayed below rule.min_progress_m.
  bool stalled() const { return stalled_; }
  double stall_time_s() const { return stall_time_s_; }  ///< the end of the first such window
  /// x of the furthest point reached before the stall: where the climb failed.
  double stall_x_m() const { return stall_x_m_; }
  /// Ground-plane distance from the first recorded position [m], at the end
  /// and at the furthest point of the run (where a climb stalled).
  double distance_m() const;
  double max_distance_m() const { return max_distance_m_; }
  double x_m() const { return last_.x(); }
  double x_at_max_distance_m() const { return x_at_max_m_; }

 private:
  struct Sample {
    double t_s;
    Eigen::Vector2d p_m;
    Eigen::Vector2d forward;  ///< unit, ground plane
    bool driving;
  };
  bool window_stalls() const;

  StallRule rule_;
  bool stalled_ = false;
  double stall_time_s_ = 0.0;
  double stall_x_m_ = 0.0;
  std::deque<Sample> window_;
  Eigen::Vector2d start_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d last_ = Eigen::Vector3d::Zero();
  double max_distance_m_ = 0.0;
  double x_at_max_m_ = 0.0;
  bool started_ = false;
  double next_sample_s_ = 0.0;
};

}  // namespace wtim::vehicle
