// The parts of the extension module _wtim, one file each.  The Python
// package (python/wtim/) builds its API on these; nothing here is public.
#pragma once

#include <pybind11/pybind11.h>

namespace wtim::python {

void register_errors(pybind11::module_& m);  ///< exception types and translators
void register_model(pybind11::module_& m);   ///< ModelCore: evaluate, solve, toml_dumps
void register_jobs(pybind11::module_& m);    ///< fit, compare, diagnose (wtim::api)
void register_io(pybind11::module_& m);      ///< candump and LCM log readers
void register_soils(pybind11::module_& m);   ///< the soil classes of soils.toml
void register_lcm(pybind11::module_& m);     ///< live LCM over liblcm

}  // namespace wtim::python
