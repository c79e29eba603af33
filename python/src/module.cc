// The _safevln extension behind the `safevln` Python package. safevln's InputError and
// ConfigError become Python exceptions (subclasses of ValueError) with the one-line message the
// CLI prints: "<file>: <field>: <problem>".
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "safevln/core/error.h"

namespace py = pybind11;

PYBIND11_MODULE(_safevln, m) {
  m.doc() = "safevln: collision-safe vision-and-language navigation (Safe-VLN) for Python.";
  static py::exception<safevln::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<safevln::ConfigError> config_error(m, "ConfigError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const safevln::InputError& e) {
      input_error(e.what());
    } catch (const safevln::ConfigError& e) {
      config_error(e.what());
    }
  });
  input_error.doc() = "A file or value whose content is not what safevln expects.";
  config_error.doc() = "A configuration value outside its valid range.";
  safevln::python::BindSim(m);
  safevln::python::BindEnv(m);
  safevln::python::BindNn(m);
  py::module_ safety = m.def_submodule("safety", "Safe-VLN's safety layer (ETPNav conventions).");
  safevln::python::BindSafety(safety);
  py::module_ data = m.def_submodule("data", "R2R-CE episode and ground-truth files.");
  safevln::python::BindData(data);
}
