// C++ exceptions as Python ones: a bad config or request is a ValueError
// (wtim.ConfigError is one) naming the key or argument and the value.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "wtim/api/request_error.h"
#include "wtim/config/config_reader.h"

namespace py = pybind11;

namespace wtim::python {

void register_errors(py::module_& m) {
  static py::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      config_error(e.what());
    } catch (const api::RequestError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace wtim::python
