#include "wtim/api/row_loops.h"

#include <limits>

#include "wtim/equilibrium.h"
#include "wtim/evaluator.h"

namespace wtim::api {

namespace {
constexpr std::size_t kFields = kWheelRecordFields.size();

Status evaluate_row(const ModelConfig& model, RowMode mode, double first, double slip, double slip_angle_rad,
                    WheelOutput<double>* out) {
  if (mode == RowMode::kAtSinkage) {
    return evaluate_at_sinkage(model.params, model.options, first, slip, slip_angle_rad, out);
  }
  EquilibriumResult eq;
  const Status st = solve_equilibrium(model.params, model.options, first, slip, slip_angle_rad, {}, &eq);
  *out = eq.output;
  return st;
}
}  // namespace

std::size_t evaluate_rows(const ModelConfig& model, RowMode mode, const RowInputs& in, const RowOutputs& out) {
  for (std::size_t i = 0; i < in.rows; ++i) {
    WheelOutput<double> w;
    const Status st = evaluate_row(model, mode, in.first[i], in.slip[i], in.slip_angle_deg[i] * kDegToRad, &w);
    out.status[i] = st;
    double* row = out.values + i * kFields;
    if (st.ok()) {
      const auto v = wheel_record_values(w);
      for (std::size_t k = 0; k < kFields; ++k) row[k] = v[k];
    } else {
      for (std::size_t k = 0; k < kFields; ++k) row[k] = std::numeric_limits<double>::quiet_NaN();
    }
    if (st.code == StatusCode::kInvalidInput) return i;
  }
  return in.rows;
}

}  // namespace wtim::api
