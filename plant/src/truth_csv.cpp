#include "wtim/plant/truth_csv.h"

#include <cstring>
#include <iomanip>

namespace wtim::plant {

namespace {

/// Enough digits that a float32 frame value and its truth can be compared.
constexpr int kCsvDigits = 10;

template <typename F>
void for_each_soil_param(F&& f) {
  for (const ParamInfo& info : kCoreParamInfo) {
    if (std::strncmp(info.path, "soil.", 5) == 0) f(info);
  }
}

}  // namespace

void write_truth_csv_header(std::ostream& out) {
  out << "time_s,wheel,node_id,phase,phase_name,slip,slip_angle_deg,load_N,wheel_speed_rad_s,soil_torque_Nm,"
         "wheel_torque_Nm,drawbar_N,lateral_N,sinkage_m,motor_current_A,lifted,axis_state,status";
  for_each_soil_param([&](const ParamInfo& info) { out << ',' << info.path; });
  out << '\n';
}

void write_truth_csv_row(std::ostream& out, const WheelPlant& plant, std::size_t wheel) {
  const WheelTruth& t = plant.truth(wheel);
  const TruthPhase& phase = plant.phase(t.phase);
  const std::ios::fmtflags flags = out.flags();
  const std::streamsize precision = out.precision(kCsvDigits);
  out << std::fixed << std::setprecision(6) << t.time_s << std::defaultfloat << std::setprecision(kCsvDigits) << ','
      << static_cast<int>(plant.config().wheels[wheel].wheel_index) << ','
      << static_cast<int>(plant.config().wheels[wheel].node_id) << ',' << t.phase << ',' << phase.name << ',' << t.slip
      << ',' << t.slip_angle_rad / kDegToRad << ',' << t.load_N << ',' << t.wheel_speed_rad_s << ',' << t.soil_torque_Nm
      << ',' << t.wheel_torque_Nm << ',' << t.drawbar_N << ',' << t.lateral_N << ',' << t.sinkage_m << ','
      << t.motor_current_A << ',' << (t.lifted ? 1 : 0) << ',' << static_cast<int>(t.axis_state) << ','
      << status_name(t.status.code);
  for_each_soil_param([&](const ParamInfo& info) { out << ',' << config_value(phase.model.params, info.id); });
  out << '\n';
  out.flags(flags);
  out.precision(precision);
}

}  // namespace wtim::plant
