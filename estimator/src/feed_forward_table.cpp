#include "wtim/estimator/feed_forward_table.h"

#include <algorithm>
#include <cmath>

namespace wtim::estimator {

namespace {
double node(double from, double to, int n, int i) { return from + (to - from) * i / (n - 1); }

Uncertain lerp(const Uncertain& a, const Uncertain& b, double f) {
  return {a.value + f * (b.value - a.value), a.sigma + f * (b.sigma - a.sigma), a.outside_data || b.outside_data};
}

bool grid_ok(const FeedForwardGrid& g) {
  return g.loads >= 2 && g.loads <= FeedForwardTable::kMaxLoads && g.slips >= 2 &&
         g.slips <= FeedForwardTable::kMaxSlips && g.load_min_N > 0.0 && g.load_max_N > g.load_min_N &&
         g.slip_from > -1.0 && g.slip_to > g.slip_from && g.slip_to < 1.0 && std::isfinite(g.slip_angle_rad);
}
}  // namespace

bool FeedForwardTable::build(const EstimateView& e, const FeedForwardGrid& grid) {
  valid_ = false;
  failed_nodes_ = 0;
  if (!grid_ok(grid)) return false;
  grid_ = grid;
  for (int i = 0; i < grid.loads; ++i) {
    LoadRow& row = rows_[static_cast<std::size_t>(i)];
    const double load = node(grid.load_min_N, grid.load_max_N, grid.loads, i);
    MaxDrawbar best;
    row.optimum_ok = max_drawbar(e, load, grid.slip_from, grid.slip_to, grid.slip_angle_rad, &best).ok();
    failed_nodes_ += row.optimum_ok ? 0 : 1;
    row.optimal_slip = best.slip;
    row.max_drawbar_N = best.drawbar_N;
    for (int j = 0; j < grid.slips; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double slip = node(grid.slip_from, grid.slip_to, grid.slips, j);
      row.torque_ok[k] = torque_for_slip(e, load, slip, grid.slip_angle_rad, &row.torque_Nm[k]).ok();
      failed_nodes_ += row.torque_ok[k] ? 0 : 1;
    }
  }
  valid_ = true;
  return true;
}

bool FeedForwardTable::locate(double x, double from, double to, int n, int* i, double* f) {
  if (!(x >= from && x <= to)) return false;  // NaN too
  const double u = (x - from) / (to - from) * (n - 1);
  *i = std::min(n - 2, static_cast<int>(u));
  *f = u - *i;
  return true;
}

FeedForwardPoint FeedForwardTable::at(double load_N, double target_slip) const {
  FeedForwardPoint p;
  int i = 0, j = 0;
  double fl = 0.0, fs = 0.0;
  if (!valid_ || !locate(load_N, grid_.load_min_N, grid_.load_max_N, grid_.loads, &i, &fl) ||
      !locate(target_slip, grid_.slip_from, grid_.slip_to, grid_.slips, &j, &fs)) {
    return p;
  }
  const LoadRow& a = rows_[static_cast<std::size_t>(i)];
  const LoadRow& b = rows_[static_cast<std::size_t>(i + 1)];
  const auto k = static_cast<std::size_t>(j);
  if (!a.optimum_ok || !b.optimum_ok || !a.torque_ok[k] || !a.torque_ok[k + 1] || !b.torque_ok[k] ||
      !b.torque_ok[k + 1]) {
    return p;
  }
  p.optimal_slip = lerp(a.optimal_slip, b.optimal_slip, fl);
  p.max_drawbar_N = lerp(a.max_drawbar_N, b.max_drawbar_N, fl);
  p.torque_Nm = lerp(lerp(a.torque_Nm[k], a.torque_Nm[k + 1], fs), lerp(b.torque_Nm[k], b.torque_Nm[k + 1], fs), fl);
  p.valid = true;
  return p;
}

}  // namespace wtim::estimator
