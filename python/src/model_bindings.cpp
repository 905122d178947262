// ModelCore: one model config, evaluated over numpy columns with the GIL
// released (api/row_loops.h), and the TOML writer of a config dict.
#include <chrono>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include "bindings.h"
#include "wtim/api/config_priors.h"
#include "wtim/api/row_loops.h"
#include "wtim/equilibrium.h"
#include "wtim/io/status_message.h"

namespace py = pybind11;

namespace wtim::python {

namespace {
using Column = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A Python value as a TOML node; `key` names it in the error.
toml::table to_table(const py::dict& d, const std::string& prefix);

void append_node(toml::array* out, const py::handle& v, const std::string& key);

template <typename Insert>
void insert_value(const py::handle& v, const std::string& key, Insert insert) {
  if (py::isinstance<py::bool_>(v)) {
    insert(v.cast<bool>());
  } else if (py::isinstance<py::int_>(v)) {
    insert(v.cast<std::int64_t>());
  } else if (py::isinstance<py::float_>(v)) {
    insert(v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    insert(v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    insert(to_table(v.cast<py::dict>(), key + "."));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    toml::array a;
    int i = 0;
    for (const py::handle& item : v) append_node(&a, item, key + "[" + std::to_string(i++) + "]");
    insert(std::move(a));
  } else if (py::hasattr(v, "item")) {  // a numpy scalar
    insert_value(v.attr("item")(), key, insert);
  } else {
    throw py::type_error(key + ": a " + py::str(py::type::of(v)).cast<std::string>() +
                         " has no TOML form (use bool, int, float, str, list or dict)");
  }
}

void append_node(toml::array* out, const py::handle& v, const std::string& key) {
  insert_value(v, key, [out](auto&& x) { out->push_back(std::forward<decltype(x)>(x)); });
}

toml::table to_table(const py::dict& d, const std::string& prefix) {
  toml::table t;
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    insert_value(v, prefix + key, [&t, &key](auto&& x) { t.insert_or_assign(key, std::forward<decltype(x)>(x)); });
  }
  return t;
}

std::string toml_dumps(const py::dict& d) {
  std::ostringstream out;
  out << toml::toml_formatter(to_table(d, ""));
  return out.str() + "\n";
}

/// One config's model, checked like every tool checks it.
class ModelCore {
 public:
  ModelCore(const std::string& toml_text, const std::string& source)
      : model_(api::model_config_with_estimator_tables(ConfigReader::from_string(toml_text, source))) {}

  double radius_m() const { return model_.params.radius_m(); }

  /// (values [n x fields], status codes [n], [(row, field, value, message)] of the failed rows).
  py::tuple evaluate(api::RowMode mode, const Column& first, const Column& slip, const Column& slip_angle_deg) const {
    const std::size_t n = static_cast<std::size_t>(first.size());
    if (static_cast<std::size_t>(slip.size()) != n || static_cast<std::size_t>(slip_angle_deg.size()) != n) {
      throw py::value_error("the input columns differ in length");
    }
    py::array_t<double> values({n, kWheelRecordFields.size()});
    std::vector<Status> status(n);  // one allocation per call, none per row
    api::RowInputs in{first.data(), slip.data(), slip_angle_deg.data(), n};
    api::RowOutputs out{values.mutable_data(), status.data()};
    std::size_t bad = n;
    {
      py::gil_scoped_release release;
      bad = api::evaluate_rows(model_, mode, in, out);
    }
    if (bad < n) {
      const Status& st = status[bad];
      throw py::value_error(fmt::format("{}[{}] = {}: {}", st.field, bad, st.value, st.reason));
    }
    py::array_t<std::uint8_t> codes(static_cast<py::ssize_t>(n));
    auto c = codes.mutable_unchecked<1>();
    py::list failed;
    for (std::size_t i = 0; i < n; ++i) {
      c(static_cast<py::ssize_t>(i)) = static_cast<std::uint8_t>(status[i].code);
      if (!status[i].ok()) {
        failed.append(py::make_tuple(i, status[i].field, status[i].value, status_message(status[i])));
      }
    }
    return py::make_tuple(values, codes, failed);
  }

  /// Seconds of the bare C++ loop of solve over the same rows (the
  /// benchmark's reference for the vectorised call's overhead).
  double time_solve_loop(const Column& load, const Column& slip, const Column& slip_angle_deg) const {
    const std::size_t n = static_cast<std::size_t>(load.size());
    const double *w = load.data(), *s = slip.data(), *b = slip_angle_deg.data();
    double checksum = 0.0;
    py::gil_scoped_release release;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) {
      EquilibriumResult eq;
      if (solve_equilibrium(model_.params, model_.options, w[i], s[i], b[i] * kDegToRad, {}, &eq).ok()) {
        checksum += eq.output.sinkage_m;
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return checksum == std::numeric_limits<double>::infinity() ? -1.0 : seconds;  // keeps the loop
  }

 private:
  ModelConfig model_;
};
}  // namespace

void register_model(py::module_& m) {
  py::enum_<api::RowMode>(m, "RowMode")
      .value("AT_SINKAGE", api::RowMode::kAtSinkage)
      .value("AT_LOAD", api::RowMode::kAtLoad);
  py::class_<ModelCore>(m, "ModelCore")
      .def(py::init<const std::string&, const std::string&>(), py::arg("toml_text"), py::arg("source"))
      .def_property_readonly("radius_m", &ModelCore::radius_m)
      .def("evaluate", &ModelCore::evaluate)
      .def("time_solve_loop", &ModelCore::time_solve_loop);
  m.def("toml_dumps", &toml_dumps, "A config dict as TOML text");
  std::vector<std::string> names;
  for (int c = 0; c <= static_cast<int>(StatusCode::kNumericalFailure); ++c) {
    names.push_back(status_name(static_cast<StatusCode>(c)));
  }
  m.attr("STATUS_NAMES") = names;
  std::vector<std::string> fields(kWheelRecordFields.begin(), kWheelRecordFields.end());
  m.attr("RECORD_FIELDS") = fields;
}

}  // namespace wtim::python
