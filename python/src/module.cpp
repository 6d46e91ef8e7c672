// The compiled part of the kinsweep Python package. The package (kinsweep/__init__.py)
// re-exports everything; see docs/python.md.
#include "bindings.hpp"
#include "kinsweep/core/error.hpp"

PYBIND11_MODULE(_kinsweep, m) {
  namespace py = pybind11;
  m.doc() = "kinsweep: real-time, conservative continuous collision detection for kinematic trees.";
  // Every invalid input raises kinsweep.Error, with the message the command line prints.
  py::register_exception<kinsweep::Error>(m, "Error", PyExc_ValueError);
  kinsweep::python::bind_model(m);
  kinsweep::python::bind_monitor(m);
  kinsweep::python::bind_functions(m);
  kinsweep::python::bind_srdf(m);
}
