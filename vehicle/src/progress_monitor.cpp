#include "wtim/vehicle/progress_monitor.h"

namespace wtim::vehicle {

void ProgressMonitor::record(double t_s, const Eigen::Vector3d& p_W_m, const Eigen::Vector3d& forward_W,
                             bool driving) {
  last_ = p_W_m;
  if (!started_) {
    start_ = p_W_m.head<2>();
    x_at_max_m_ = p_W_m.x();
    started_ = true;
    next_sample_s_ = t_s;
  }
  const double d = distance_m();
  if (d > max_distance_m_) {
    max_distance_m_ = d;
    x_at_max_m_ = p_W_m.x();
  }
  if (t_s < next_sample_s_) return;
  next_sample_s_ = t_s + rule_.sample_period_s;
  const Eigen::Vector2d f = forward_W.head<2>();
  const double n = f.norm();
  window_.push_back({t_s, p_W_m.head<2>(), n > 0.0 ? Eigen::Vector2d(f / n) : Eigen::Vector2d::Zero(), driving});
  while (window_.size() > 2 && window_[1].t_s <= t_s - rule_.window_s) window_.pop_front();
  if (!stalled_ && window_stalls()) {
    stalled_ = true;
    stall_time_s_ = t_s;
    stall_x_m_ = x_at_max_m_;
  }
}

bool ProgressMonitor::window_stalls() const {
  if (window_.size() < 2 || window_.back().t_s - window_.front().t_s < rule_.window_s) return false;
  for (const Sample& s : window_) {
    if (!s.driving) return false;
  }
  const double progress_m = (window_.back().p_m - window_.front().p_m).dot(window_.back().forward);
  return progress_m < rule_.min_progress_m;
}

double ProgressMonitor::distance_m() const { return (last_.head<2>() - start_).norm(); }

}  // namespace wtim::vehicle
