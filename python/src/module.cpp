// The extension module capsule._capsule (issue 17). The package capsule (python/capsule/)
// re-exports it by area: capsule.geometry, capsule.aero, capsule.stability, capsule.flight,
// capsule.studies, and the names scripts use most at the top level (docs/python.md).
#include "bindings.hpp"
#include "capsule/common/error.hpp"
#include "capsule/version.hpp"

PYBIND11_MODULE(_capsule, m) {
  namespace py = pybind11;
  m.doc() = "capsule's compiled core; import the package capsule rather than this module.";
  m.attr("__version__") = capsule::kVersion;
  // The library's invalid-input error, with its message (it names the value, flag or file).
  py::register_exception<capsule::InputError>(m, "InputError", PyExc_ValueError);
  m.attr("InputError").attr("__module__") = "capsule";
  m.attr("InputError").attr("__doc__") =
      "Invalid input: a bad or unreadable file, an impossible value. A ValueError; its message names the "
      "value or file and what is wrong with it, as the command line's does.";
  capsule::python::bind_geometry(m);
  capsule::python::bind_aero(m);
  capsule::python::bind_stability(m);
  capsule::python::bind_flight(m);
  capsule::python::bind_studies(m);
}
