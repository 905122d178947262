// The robot's inputs besides CAN that the plant produces, with noise: speed
// over ground, and the optional drawbar pull and sinkage of a testbed.  The
// node uses them in-process; wtim-plant publishes them on LCM.
#pragma once

#include <array>
#include <cstddef>

#include "wtim/plant/plant_config.h"

namespace wtim::plant {

struct WheelInputs {
  double v_x_m_s = 0.0;    ///< [m/s] wheel centre along its heading
  double v_y_m_s = 0.0;    ///< [m/s] across it, positive left
  double drawbar_N = 0.0;  ///< [N] valid when drawbar_valid
  double lateral_N = 0.0;  ///< [N] valid when drawbar_valid
  double sinkage_m = 0.0;  ///< [m] valid when sinkage_valid
  double load_N = 0.0;     ///< [N] the static load (0 when lifted)
  bool speed_valid = false;
  bool drawbar_valid = false;
  bool sinkage_valid = false;
};

struct RobotInputs {
  double time_s = 0.0;            ///< [s] the plant's last step
  double ground_speed_m_s = 0.0;  ///< [m/s] |v| of the vehicle over ground
  double v_x_m_s = 0.0;           ///< [m/s] vehicle, body frame
  double v_y_m_s = 0.0;           ///< [m/s]
  double speed_sigma_m_s = 0.0;   ///< [m/s] noise sigma of every speed here
  double drawbar_sigma_N = 0.0;   ///< [N]
  double sinkage_sigma_m = 0.0;   ///< [m]
  std::size_t num_wheels = 0;
  std::array<WheelInputs, kMaxPlantWheels> wheels{};
};

}  // namespace wtim::plant
