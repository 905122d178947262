// The project's own log readers for Python: candump -L logs (drivers) and
// lcm-logger files (io/lcm_log.h, which checks every event header; liblcm's
// reader crashed on a corrupt one).  Columns come back as lists; the Python
// side makes the DataFrames.
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "wtim/drivers/candump_log.hpp"
#include "wtim/io/lcm_log.h"
#include "wtim/node/can_front_end.h"
#include "wtim/node/node_config.h"

namespace py = pybind11;

namespace wtim::python {

namespace {
std::string hex_of(const drivers::CanFrame& f) {
  std::string out;
  for (std::size_t i = 0; i < f.len && !f.remote; ++i) out += fmt::format("{:02X}", f.data[i]);
  return out;
}

/// (columns, malformed [(line, reason)], blank lines).  Raises OSError when the file cannot be read.
py::tuple read_candump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw py::value_error("read_candump: cannot open '" + path + "'");
  drivers::CandumpReader reader(in);
  std::vector<double> time_s;
  std::vector<std::string> interface, data;
  std::vector<std::uint32_t> id;
  std::vector<int> len;
  std::vector<bool> extended, remote, error, fd;
  py::list malformed;
  drivers::CandumpRecord rec;
  for (;;) {
    const auto outcome = reader.next(rec);
    if (outcome == drivers::CandumpReader::Outcome::kEnd) break;
    if (outcome == drivers::CandumpReader::Outcome::kMalformed) {
      malformed.append(py::make_tuple(reader.last_error().line_number,
                                      drivers::log_line_error_name(reader.last_error().reason)));
      continue;
    }
    const drivers::CanFrame& f = rec.frame;
    time_s.push_back(f.time_s());
    interface.emplace_back(rec.interface());
    id.push_back(f.id);
    extended.push_back(f.extended);
    remote.push_back(f.remote);
    error.push_back(f.error);
    fd.push_back(f.fd);
    len.push_back(f.len);
    data.push_back(hex_of(f));
  }
  py::dict cols;
  cols["time_s"] = time_s;
  cols["interface"] = interface;
  cols["id"] = id;
  cols["extended"] = extended;
  cols["remote"] = remote;
  cols["error"] = error;
  cols["fd"] = fd;
  cols["len"] = len;
  cols["data"] = data;
  return py::make_tuple(cols, malformed, reader.blank_lines());
}

/// The log's frames through the node's front end (the config's protocol
/// decoder, drivetrain and wheel map): (wheel measurement columns, counters).
py::tuple read_candump_wheels(const std::string& path, const std::string& node_config) {
  std::ifstream in(path);
  if (!in) throw py::value_error("read_candump: cannot open '" + path + "'");
  node::CanFrontEnd front(node::load_node_config(node_config));
  drivers::CandumpReader reader(in);
  std::vector<double> time_s, motor_speed, wheel_speed, current, motor_torque, wheel_torque;
  std::vector<int> wheel, node_id;
  std::vector<std::string> torque_source;
  drivers::CandumpRecord rec;
  drivers::WheelMeasurement w;
  for (auto o = reader.next(rec); o != drivers::CandumpReader::Outcome::kEnd; o = reader.next(rec)) {
    if (o != drivers::CandumpReader::Outcome::kRecord || !front.handle(rec.frame, w)) continue;
    time_s.push_back(w.time_s);
    wheel.push_back(w.wheel_index);
    node_id.push_back(w.node_id);
    motor_speed.push_back(w.motor_speed_rad_s);
    wheel_speed.push_back(w.wheel_speed_rad_s);
    current.push_back(w.motor_current_A);
    motor_torque.push_back(w.motor_torque_Nm);
    wheel_torque.push_back(w.wheel_torque_Nm);
    torque_source.emplace_back(w.torque_source == drivers::TorqueSource::kFromCurrent ? "current" : "drive_estimate");
  }
  py::dict cols;
  cols["time_s"] = time_s;
  cols["wheel"] = wheel;
  cols["node_id"] = node_id;
  cols["motor_speed_rad_s"] = motor_speed;
  cols["wheel_speed_rad_s"] = wheel_speed;
  cols["motor_current_A"] = current;
  cols["motor_torque_Nm"] = motor_torque;
  cols["wheel_torque_Nm"] = wheel_torque;
  cols["torque_source"] = torque_source;
  const node::CanStats& s = front.stats();
  py::dict rejected;
  for (std::size_t r = 0; r < drivers::kNumRejectReasons; ++r) {
    rejected[drivers::reject_reason_name(static_cast<drivers::RejectReason>(r))] = s.rejected.counts[r];
  }
  py::dict counters;
  counters["frames"] = s.frames_received;
  counters["decoded"] = s.frames_accepted;
  counters["rejected"] = rejected;
  counters["measurements"] = s.measurements;
  counters["skewed_pairs"] = s.skewed_pairs;
  counters["unmapped_nodes"] = s.unmapped_nodes;
  counters["malformed_lines"] = reader.malformed();
  return py::make_tuple(cols, counters);
}

/// ([(channel, timestamp_us, event_number, offset, data bytes)], [(offset, skipped bytes, reason)]).
py::tuple read_lcm_log(const std::string& path) {
  LcmLogReader reader;
  std::string error;
  if (!reader.open(path, &error)) throw py::value_error("read_lcm_log: " + error);
  py::list events;
  LcmLogEvent e;
  while (reader.next(&e)) {
    events.append(py::make_tuple(e.channel, e.timestamp_us, e.event_number, e.offset,
                                 py::bytes(reinterpret_cast<const char*>(e.data.data()), e.data.size())));
  }
  py::list corruptions;
  for (const LcmLogCorruption& c : reader.corruptions()) {
    corruptions.append(py::make_tuple(c.offset, c.skipped_bytes, c.reason));
  }
  return py::make_tuple(events, corruptions);
}
}  // namespace

void register_io(py::module_& m) {
  m.def("read_candump", &read_candump, py::arg("path"));
  m.def("read_candump_wheels", &read_candump_wheels, py::arg("path"), py::arg("node_config"));
  m.def("read_lcm_log", &read_lcm_log, py::arg("path"));
}

}  // namespace wtim::python
