// What a `wtim-vehicle` run writes besides the HIL logs: the trajectory and
// wheel-force CSVs, sampled every `every` steps, and the summary text
// (real-time factor, the static soil contact and its wheel-hop frequency,
// the final state, the slope prediction, the wheel events).  The tool's main
// only parses flags and steps the simulation.
#pragma once

#include <fstream>
#include <string>

#include "wtim/vehicle/simulation.h"
#include "wtim/vehicle/vehicle_spec.h"

namespace wtim::vehicle {

/// DIR/trajectory.csv and DIR/wheel_forces.csv, header first.
class RunCsv {
 public:
  explicit RunCsv(const std::string& out_dir);
  /// One row of the chassis, and one per wheel, at the simulation's time.
  void write(const Simulation& sim, const VehicleSpec& spec);
  void close();

 private:
  std::ofstream trajectory_;
  std::ofstream wheels_;
};

/// sqrt(k g / W): the wheel-hop frequency of the static contact [rad/s],
/// k the soil's tangent stiffness at the static sinkage, W the static load.
double wheel_hop_rad_s(const SoilClass& soil, const VehicleSpec& spec);

struct RunFacts {
  std::string scenario, config;
  double wall_s = 0.0;  ///< of the stepping loop, CSV included
};

/// The summary's text up to the HIL part (`extra` is appended before the
/// engine contacts and the wheel events).
std::string run_summary(const Simulation& sim, const VehicleSpec& spec, const RunFacts& facts,
                        const std::string& extra = "");

}  // namespace wtim::vehicle
