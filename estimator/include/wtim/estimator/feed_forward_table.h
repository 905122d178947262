// The feed-forward of one soil estimate, tabulated over wheel load and target
// slip, for the node's fast path (issue 17, item 5).  The estimation thread
// builds it after each estimate: equilibrium solves with Jets, milliseconds,
// allocating (feed_forward.h).  The fast path reads it on every CAN sample
// by interpolation: fixed size, no allocation, no solve.  Values and their
// sigmas are interpolated linearly between nodes (in load for the optimum,
// bilinearly for the torque); FeedForwardTable's test bounds that error
// against the direct computation at the midpoints.
#pragma once

#include <array>
#include <cstdint>

#include "wtim/estimator/feed_forward.h"

namespace wtim::estimator {

struct FeedForwardGrid {
  double load_min_N = 0.0;
  double load_max_N = 0.0;
  int loads = 9;             ///< nodes in load, >= 2
  double slip_from = 0.02;   ///< target slips tabulated, and the search range of the maximum drawbar pull
  double slip_to = 0.9;
  int slips = 23;            ///< nodes in slip, >= 2
  double slip_angle_rad = 0.0;
};

/// What the fast path publishes for one wheel.
struct FeedForwardPoint {
  Uncertain optimal_slip;    ///< slip of maximum drawbar pull at the load
  Uncertain max_drawbar_N;   ///< that maximum
  Uncertain torque_Nm;       ///< wheel torque for the target slip at the load
  /// False when the load or the target slip lies outside the table, or a
  /// node it would use had no prediction: nothing is extrapolated.
  bool valid = false;
};

class FeedForwardTable {
 public:
  static constexpr int kMaxLoads = 16;
  static constexpr int kMaxSlips = 48;

  /// Tabulates the estimate over the grid.  False (and the table invalid)
  /// for a malformed grid; nodes the model cannot evaluate are marked and
  /// counted in failed_nodes().
  bool build(const EstimateView& e, const FeedForwardGrid& grid);

  /// The feed-forward at one load and target slip.  Allocation-free.
  FeedForwardPoint at(double load_N, double target_slip) const;

  bool valid() const { return valid_; }
  const FeedForwardGrid& grid() const { return grid_; }
  int failed_nodes() const { return failed_nodes_; }
  std::int64_t estimate_sequence = -1;  ///< the soil_estimate_t it was built from

 private:
  struct LoadRow {
    bool optimum_ok = false;
    Uncertain optimal_slip, max_drawbar_N;
    std::array<bool, kMaxSlips> torque_ok{};
    std::array<Uncertain, kMaxSlips> torque_Nm{};
  };
  /// Node index and fraction of x on [from, to] with n nodes; false outside.
  static bool locate(double x, double from, double to, int n, int* i, double* f);

  FeedForwardGrid grid_;
  std::array<LoadRow, kMaxLoads> rows_{};
  bool valid_ = false;
  int failed_nodes_ = 0;
};

}  // namespace wtim::estimator
