#include "summary.h"

namespace wtim::plant_tool {

namespace {

nlohmann::json plant_counters(const plant::PlantCounters& k) {
  nlohmann::json cyclic;
  const char* names[] = {"heartbeat", "encoder", "iq", "torques", "bus_voltage"};
  for (std::size_t i = 0; i < plant::kNumCyclic; ++i) cyclic[names[i]] = k.cyclic[i];
  return {{"frames_sent", k.frames_sent},
          {"cyclic", cyclic},
          {"suppressed_while_down", k.suppressed_while_down},
          {"rtr_replies", k.rtr_replies},
          {"rtr_unanswered", k.rtr_unanswered},
          {"frames_while_down", k.frames_while_down},
          {"velocity_commands", k.velocity_commands},
          {"rejected_commands", k.rejected_commands},
          {"foreign_frames", k.foreign_frames},
          {"ignored_frames", k.ignored_frames},
          {"truth_failures", k.truth_failures},
          {"rejected_calls", k.rejected_calls},
          {"reboots", k.reboots}};
}

nlohmann::json fault_counters(const plant::FaultCounters& k) {
  return {{"received", k.received},
          {"delivered", k.delivered},
          {"corrupted", k.corrupted},
          {"corrupted_dlc", k.corrupted_dlc},
          {"corrupted_nan", k.corrupted_nan},
          {"dropped_loss", k.dropped_loss},
          {"dropped_burst", k.dropped_burst},
          {"bursts", k.bursts},
          {"dropped_overflow", k.dropped_overflow},
          {"delayed", k.delayed},
          {"stalled", k.stalled},
          {"flood", k.flood},
          {"pending", k.pending},
          {"balanced", k.balanced()}};
}

}  // namespace

nlohmann::json summary(const plant::WheelPlant& plant, const plant::FaultInjector& injector, const BusSink& bus,
                       const drivers::FdTransport* can, const PublishCounters& published, const RunResult& run) {
  nlohmann::json out;
  out["run_s"] = run.run_s;
  out["interrupted"] = run.interrupted;
  out["plant"] = plant_counters(plant.counters());
  out["faults"] = fault_counters(injector.counters());
  out["bus"] = {{"written", bus.written()},
                {"write_failures", bus.write_failures()},
                {"logged", bus.logged()},
                {"frames_read", run.frames_read},
                {"read_failures", run.read_failures}};
  if (can != nullptr) {
    const drivers::TransportCounters& t = can->counters();
    out["bus"]["transport"] = {{"frames_written", t.frames_written}, {"write_would_block", t.write_would_block},
                               {"write_errors", t.write_errors},     {"bad_size", t.bad_size},
                               {"malformed", t.malformed},           {"read_errors", t.read_errors}};
  }
  out["lcm"] = {{"ground_speed", published.ground_speed},
                {"drawbar", published.drawbar},
                {"sinkage", published.sinkage},
                {"failures", published.failures}};
  out["truth_rows"] = run.truth_rows;
  return out;
}

}  // namespace wtim::plant_tool
