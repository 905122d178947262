// _wtim: the C++ behind the Python package `wtim`.
#include "bindings.h"

PYBIND11_MODULE(_wtim, m) {
  m.doc() = "The C++ core of the wtim Python package; use `import wtim`.";
  wtim::python::register_errors(m);
  wtim::python::register_model(m);
  wtim::python::register_jobs(m);
  wtim::python::register_io(m);
  wtim::python::register_soils(m);
  wtim::python::register_lcm(m);
}
