// The model over columns of inputs, for vectorised front ends (the Python
// package's Model.evaluate and Model.solve).  Inputs and outputs are the
// caller's arrays; nothing is allocated per row, so the loop can run with
// Python's GIL released.
#pragma once

#include <cstddef>

#include "wtim/config/model_config.h"
#include "wtim/io/wheel_record.h"
#include "wtim/status.h"

namespace wtim::api {

enum class RowMode {
  kAtSinkage,  ///< column 0 is sinkage_m: evaluate_at_sinkage
  kAtLoad,     ///< column 0 is load_N: solve_equilibrium (F_z = W)
};

struct RowInputs {
  const double* first = nullptr;           ///< sinkage_m or load_N, by RowMode
  const double* slip = nullptr;
  const double* slip_angle_deg = nullptr;  ///< degrees at the edge (the Python API's unit)
  std::size_t rows = 0;
};

struct RowOutputs {
  double* values = nullptr;    ///< rows x kWheelRecordFields.size(), row-major; NaN where a row failed
  Status* status = nullptr;    ///< one per row
};

/// Evaluates every row.  Stops at the first row whose input is invalid
/// (StatusCode::kInvalidInput: NaN, a load <= 0, a slip outside [-1, 1], ...)
/// and returns its index; returns `rows` when every input was valid.  A model
/// outcome (no equilibrium, sinkage beyond the radius) is that row's status.
std::size_t evaluate_rows(const ModelConfig& model, RowMode mode, const RowInputs& in, const RowOutputs& out);

}  // namespace wtim::api
