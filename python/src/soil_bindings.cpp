// The soil classes of data/soils.toml with their spread, in config units,
// for sampling soils by class (wtim.batch.mobility_monte_carlo).
#include <string>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "wtim/estimator/soil_library.h"

namespace py = pybind11;

namespace wtim::python {

namespace {
/// [{id, number, name, values: {dotted path: (value, std)}}], config units.
py::list soil_classes(const std::string& path) {
  const estimator::SoilLibrary lib =
      estimator::SoilLibrary::load(path.empty() ? estimator::default_soil_library_path() : path);
  py::list out;
  for (const estimator::SoilClass& c : lib.classes()) {
    py::dict values;
    for (const estimator::SoilValue& v : c.values) {
      const ParamInfo& info = param_info(v.id);
      values[py::str(info.path)] = py::make_tuple(v.value_si / info.config_to_si, v.std_si / info.config_to_si);
    }
    py::dict d;
    d["id"] = c.id;
    d["number"] = c.number;
    d["name"] = c.name;
    d["values"] = values;
    out.append(d);
  }
  return out;
}
}  // namespace

void register_soils(py::module_& m) {
  m.def("soil_classes", &soil_classes, py::arg("path") = "",
        "The classes of a soils.toml (default: the project's) with each value's spread as one sigma");
  m.def("default_soil_library_path", &estimator::default_soil_library_path);
}

}  // namespace wtim::python
