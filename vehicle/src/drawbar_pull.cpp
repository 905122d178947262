#include "wtim/vehicle/drawbar_pull.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "wtim/equilibrium.h"
#include "wtim/max_drawbar.h"

namespace wtim::vehicle {

std::vector<DrawbarPullPoint> drawbar_pull_curve(const Params<double>& p, const ModelOptions& opt, double load_N,
                                                 int num_slips) {
  if (num_slips < 2) throw std::invalid_argument("drawbar_pull_curve: need at least 2 slips");
  std::vector<DrawbarPullPoint> out;
  for (int i = 0; i < num_slips; ++i) {
    const double s = static_cast<double>(i) / (num_slips - 1);
    EquilibriumResult eq;
    const Status st = solve_equilibrium(p, opt, load_N, s, 0.0, EquilibriumSettings{}, &eq);
    if (!st.ok()) {
      throw std::runtime_error(std::string("drawbar_pull_curve: equilibrium failed at slip ") + std::to_string(s) +
                               ": " + status_name(st.code));
    }
    out.push_back(DrawbarPullPoint{s, eq.output.wrench.force_N.x() / eq.output.wrench.force_N.z(),
                                   eq.output.sinkage_m, eq.output.torque_Nm()});
  }
  return out;
}

SlopePrediction predict_max_slope(const Params<double>& p, const ModelOptions& opt, double weight_per_wheel_N,
                                  int num_slips) {
  constexpr double kSlopeTolerance_rad = 1e-6;
  constexpr int kMaxIterations = 30;
  MaxDrawbarSearch search;
  search.grid_points = num_slips;
  SlopePrediction pred;
  for (int iter = 0; iter < kMaxIterations; ++iter) {
    const double load = weight_per_wheel_N * std::cos(pred.slope_rad);
    DrawbarPeak best;
    const Status st = find_max_drawbar(p, opt, load, 0.0, 1.0, 0.0, search, &best);
    if (!st.ok()) {
      throw std::runtime_error(std::string("predict_max_slope: the search for the maximum drawbar pull failed: ") +
                               status_name(st.code) + " (" + st.field + " = " + std::to_string(st.value) + ")");
    }
    const double dp_over_w = best.drawbar_N / load;
    const double next = std::atan(dp_over_w);
    const bool done = std::abs(next - pred.slope_rad) < kSlopeTolerance_rad;
    pred = SlopePrediction{next, dp_over_w, best.slip, load};
    if (done) break;
  }
  return pred;
}

}  // namespace wtim::vehicle
