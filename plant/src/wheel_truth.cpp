#include "wtim/plant/wheel_truth.h"

#include "wtim/equilibrium.h"
#include "wtim/measurement.h"

namespace wtim::plant {

namespace {

SoilContact channels(const ModelConfig& model, const WheelOutput<double>& output, double wheel_speed_rad_s) {
  const ChannelPrediction<double> c = predict_channels(model.params, model.options, output, wheel_speed_rad_s);
  SoilContact out;
  out.soil_torque_Nm = output.torque_Nm();
  out.wheel_torque_Nm = c.torque_Nm;
  out.drawbar_N = c.drawbar_N;
  out.lateral_N = c.lateral_N;
  out.sinkage_m = c.sinkage_m;
  return out;
}

}  // namespace

Status soil_contact(const ModelConfig& model, double load_N, const WheelMotion& motion, double warm_sinkage_m,
                    SoilContact* out) {
  EquilibriumSettings settings;
  settings.initial_sinkage_m = warm_sinkage_m;
  EquilibriumResult result;
  const Status st =
      solve_equilibrium(model.params, model.options, load_N, motion.slip, motion.slip_angle_rad, settings, &result);
  if (st.ok()) *out = channels(model, result.output, motion.wheel_speed_rad_s);
  return st;
}

SoilContact lifted_contact(const ModelConfig& model, double wheel_speed_rad_s) {
  return channels(model, WheelOutput<double>{}, wheel_speed_rad_s);
}

}  // namespace wtim::plant
