#include "wtim/io/wheel_record.h"

#include <string_view>

#include <fmt/format.h>

#include "wtim/io/status_message.h"

namespace wtim {

std::array<double, kWheelRecordFields.size()> wheel_record_values(const WheelOutput<double>& out) {
  const Wrench<double>& w = out.wrench;
  return {w.force_N.x(),   w.force_N.y(), w.force_N.z(),   w.moment_Nm.x(), w.moment_Nm.y(), w.moment_Nm.z(),
          out.torque_Nm(), out.sinkage_m, out.theta_f_rad, out.theta_r_rad, out.theta_m_rad, out.slip};
}

nlohmann::json wheel_record_json(const WheelOutput<double>& out, const Status& st) {
  nlohmann::json j;
  const auto values = wheel_record_values(out);
  for (std::size_t i = 0; i < values.size(); ++i) {
    j[kWheelRecordFields[i]] = st.ok() ? nlohmann::json(values[i]) : nlohmann::json(nullptr);
  }
  j["status"] = status_name(st.code);
  if (!st.ok()) {
    j["message"] = status_message(st);
    j["field"] = st.field;
    j["value"] = st.value;
  }
  return j;
}

std::string csv_escape(const std::string& cell) {
  if (cell.find_first_of(",\"\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

namespace {
bool skipped(std::size_t field, SlipField slip) {
  return slip == SlipField::kOmit && std::string_view(kWheelRecordFields[field]) == "slip";
}
}  // namespace

std::string wheel_record_csv_header(SlipField slip) {
  std::string h;
  for (std::size_t i = 0; i < kWheelRecordFields.size(); ++i) {
    if (!skipped(i, slip)) h += std::string(kWheelRecordFields[i]) + ",";
  }
  return h + "status,message";
}

std::string wheel_record_csv_row(const WheelOutput<double>& out, const Status& st, SlipField slip) {
  std::string row;
  const auto values = wheel_record_values(out);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!skipped(i, slip)) row += st.ok() ? fmt::format("{:.10g},", values[i]) : std::string(",");
  }
  return row + status_name(st.code) + "," + csv_escape(st.ok() ? "" : status_message(st));
}

}  // namespace wtim
