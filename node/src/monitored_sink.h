// The node's message sink: forwards to LCM, prints each soil estimate for a
// person watching, and records the estimate latency for the exit summary.
// Shared by the live run and the replay.
#pragma once

#include <fstream>
#include <iomanip>
#include <memory>
#include <string>
#include <ostream>

#include "wtim/node/console.h"
#include "wtim/node/estimation_loop.h"
#include "wtim/node/lcm_bus.h"
#include "wtim/node/node.h"

namespace wtim::node {

/// Forwards to LCM, prints soil estimates (and writes them as CSV rows when
/// `csv` is given), and records their latency.
class MonitoredSink : public MessageSink {
 public:
  MonitoredSink(LcmBus* bus, bool print, std::ostream& out, RunSummary* s, const std::string& soil_library_path,
                std::ostream* csv = nullptr)
      : bus_(bus), class_names_(soil_library_path), print_(print), out_(out), summary_(s), csv_(csv) {
    if (csv_ != nullptr) {
      *csv_ << "time_s,sequence,cohesion_Pa,cohesion_std_Pa,friction_angle_deg,friction_angle_std_deg,"
               "shear_modulus_m,shear_modulus_std_m,terrain_class_id,terrain_class_confidence,quality_flags\n";
    }
  }
  void publish(const wheel_state_t& m) override { bus_->publish(m); }
  void publish(const traction_ff_t& m) override { bus_->publish(m); }
  void publish(const health_t& m) override { bus_->publish(m); }
  void publish(const soil_estimate_t& m) override {
    bus_->publish(m);
    summary_->estimate_latency_s.push_back(utime_to_s(m.utime) - utime_to_s(m.estimate_utime));
    if (print_) print(m);
    if (csv_ != nullptr) write_row(m);
  }

 private:
  void print(const soil_estimate_t& m) {
    constexpr double kDeg = kRadToDeg;
    const bool converged = (m.quality_flags & soil_estimate_t::QUALITY_CONVERGED) != 0;
    out_ << std::fixed << std::setprecision(1) << "estimate " << m.sequence << ": c = " << m.cohesion_Pa << " +- "
         << m.cohesion_sigma_Pa << " Pa, phi = " << std::setprecision(2) << m.friction_angle_rad * kDeg << " +- "
         << m.friction_angle_sigma_rad * kDeg << " deg, K = " << std::setprecision(2) << m.shear_modulus_m * 1e3
         << " +- " << m.shear_modulus_sigma_m * 1e3 << " mm; class " << class_names_.of(m.terrain_class_id) << " ("
         << std::setprecision(2) << m.terrain_class_confidence << "), " << (converged ? "converged" : "settling")
         << "; flags: " << describe_quality_flags(m.quality_flags, m.disagreeing_wheels) << "\n";
  }
  void write_row(const soil_estimate_t& m) {
    constexpr double kDeg = kRadToDeg;
    // Unix seconds to the microsecond: 10 significant digits, the others'
    // precision, would cut a time of 1.7e9 s to whole seconds.
    *csv_ << std::fixed << std::setprecision(6) << utime_to_s(m.utime) << std::defaultfloat << std::setprecision(10)
          << "," << m.sequence << "," << m.cohesion_Pa << ","
          << m.cohesion_sigma_Pa << "," << m.friction_angle_rad * kDeg << "," << m.friction_angle_sigma_rad * kDeg
          << "," << m.shear_modulus_m << "," << m.shear_modulus_sigma_m << "," << m.terrain_class_id << ","
          << m.terrain_class_confidence << "," << m.quality_flags << "\n";
  }
  LcmBus* bus_;
  ClassNames class_names_;
  bool print_;
  std::ostream& out_;
  RunSummary* summary_;
  std::ostream* csv_;
};

/// What the live run and the replay share: LCM, the optional estimates CSV,
/// the monitored sink and the estimation loop, set up in that order.
struct NodeOutputs {
  LcmBus bus;
  std::ofstream csv;
  std::unique_ptr<MonitoredSink> sink;
  EstimationLoop loop;

  /// False, with the reason on `err`, when any part cannot be set up.
  bool open(const NodeConfig& config, const RunOptions& options, std::ostream& out, std::ostream& err,
            RunSummary* summary) {
    std::string error;
    if (!bus.open(options.lcm_url.empty() ? config.lcm_url : options.lcm_url, config.channels, &error)) {
      err << "wtim-node: " << error << "\n";
      return false;
    }
    if (!options.estimates_csv.empty()) {
      csv.open(options.estimates_csv);
      if (!csv) {
        err << "wtim-node: --estimates-csv: cannot write '" << options.estimates_csv << "'\n";
        return false;
      }
    }
    sink = std::make_unique<MonitoredSink>(&bus, options.print_estimates, out, summary, config.soil_library_path,
                                           csv.is_open() ? &csv : nullptr);
    if (!loop.init(config, sink.get(), &error)) {
      err << "wtim-node: " << error << "\n";
      return false;
    }
    return true;
  }
};

}  // namespace wtim::node
