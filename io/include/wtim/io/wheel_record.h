// The output record of one wheel evaluation, as the CLI prints it (`wtim eval`
// JSON, `wtim sweep` CSV).  The field list is defined once, here.
#pragma once

#include <array>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "wtim/evaluator.h"
#include "wtim/status.h"

namespace wtim {

inline constexpr std::array<const char*, 12> kWheelRecordFields = {
    "Fx_N",      "Fy_N",      "Fz_N",        "Mx_Nm",       "My_Nm",       "Mz_Nm",
    "torque_Nm", "sinkage_m", "theta_f_rad", "theta_r_rad", "theta_m_rad", "slip"};

/// The numeric fields in kWheelRecordFields order.
std::array<double, kWheelRecordFields.size()> wheel_record_values(const WheelOutput<double>& out);

/// `{Fx_N: ..., ..., slip, status[, message]}`.  On failure the numbers are
/// null, `status` is the code name and `message` names the field and value.
nlohmann::json wheel_record_json(const WheelOutput<double>& out, const Status& st);

/// Whether a CSV record repeats the slip, for a table whose inputs have it already.
enum class SlipField { kInclude, kOmit };

/// CSV header and row of the same fields plus `status,message`.
std::string wheel_record_csv_header(SlipField slip = SlipField::kInclude);
std::string wheel_record_csv_row(const WheelOutput<double>& out, const Status& st,
                                 SlipField slip = SlipField::kInclude);

/// A CSV cell: quoted when it holds a comma, quote or newline.
std::string csv_escape(const std::string& cell);

}  // namespace wtim
