// The truth as CSV, one row per wheel and instant, so that HIL tests can
// compare the node's estimates with the soil the plant really had.
#pragma once

#include <ostream>

#include "wtim/plant/wheel_plant.h"

namespace wtim::plant {

/// time_s, wheel, phase, phase_name, slip, ..., status, then the phase's
/// soil.* parameters in config units (degrees for angles).
void write_truth_csv_header(std::ostream& out);
void write_truth_csv_row(std::ostream& out, const WheelPlant& plant, std::size_t wheel);

}  // namespace wtim::plant
