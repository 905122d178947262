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
  m.def("read_lcm_log", &read_lcm_log, py::arg("path"));
}

}  // namespace wtim::python
