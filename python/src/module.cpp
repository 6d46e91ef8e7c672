// The compiled part of the kinsweep Python package. The package (kinsweep/__init__.py)
// re-exports everything; see docs/python.md.
#include "bindings.hpp"
#include "kinsweep/core/error.hpp"

PYBIND11_MODULE(_kinsweep, m) {
  namespace py = pybind11;
  m.doc() = "kinsweep: real-time, conservative continuous collision detection for kinematic trees.";
  // Every invalid input raises kinsweep.Error, with the message the command line prints
  // and its place as attributes: file, line (0: unknown), key, joint, detail.
  static py::exception<kinsweep::Error> error(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const kinsweep::Error& e) {
      py::object instance = py::handle(error.ptr())(e.what());  // an instance of kinsweep.Error
      const kinsweep::ErrorContext& c = e.context();
      instance.attr("file") = c.file;
      instance.attr("line") = c.line;
      instance.attr("key") = c.key;
      instance.attr("joint") = c.joint;
      instance.attr("detail") = e.detail();
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });
  kinsweep::python::bind_model(m);
  kinsweep::python::bind_monitor(m);
  kinsweep::python::bind_functions(m);
  kinsweep::python::bind_srdf(m);
}
