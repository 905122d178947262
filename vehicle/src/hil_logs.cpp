#include "wtim/vehicle/hil_logs.h"

#include <stdexcept>

namespace wtim::vehicle {

HilLogs::HilLogs(const VehicleSpec& spec, const std::string& can_log_path, const std::string& lcm_log_path)
    : epoch_s_(spec.hil.epoch_s),
      can_out_(can_log_path),
      drives_(spec.hil, spec.wheels.size()),
      inputs_(spec.hil, spec.wheels.size()) {
  if (!spec.hil.enabled) throw std::runtime_error("scenario '" + spec.name + "' has no [hil] table");
  if (!can_out_) throw std::runtime_error("cannot write the candump log '" + can_log_path + "'");
  can_sink_ = std::make_unique<CandumpSink>(can_out_, spec.hil.interface);
  lcm_log_ = std::make_unique<lcm::LogFile>(lcm_log_path, "w");
  if (!lcm_log_->good()) throw std::runtime_error("cannot write the LCM log '" + lcm_log_path + "'");
}

void HilLogs::record(const Simulation& sim) {
  const double t_s = bus_time_s(sim);
  drives_.step(sim, t_s, *can_sink_);
  inputs_.step(sim, t_s, lcm_log_.get());
}

HilLogCounts HilLogs::counts() const {
  HilLogCounts c;
  c.frames_written = can_sink_->writer().written();
  c.frames_refused = can_sink_->writer().refused();
  c.lcm_events = inputs_.events_written();
  c.lcm_failures = inputs_.write_failures();
  return c;
}

}  // namespace wtim::vehicle
