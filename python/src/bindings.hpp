// Shared pieces of the kinsweep Python module (_kinsweep): the parts each binding file
// registers, and the conversions between Python objects and the C++ types.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>

#include "kinsweep/core/index.hpp"
#include "kinsweep/core/types.hpp"
#include "kinsweep/distance/ssch_distance.hpp"

// Typed indices (FrameIndex, BodyIndex, ...) are plain ints in Python.
template <class Tag>
struct pybind11::detail::type_caster<kinsweep::TypeSafeIndex<Tag>> {
  PYBIND11_TYPE_CASTER(kinsweep::TypeSafeIndex<Tag>, const_name("int"));
  bool load(handle src, bool convert) {
    make_caster<int> inner;
    if (!inner.load(src, convert)) return false;
    value = kinsweep::TypeSafeIndex<Tag>(cast_op<int>(inner));
    return true;
  }
  static handle cast(kinsweep::TypeSafeIndex<Tag> src, return_value_policy, handle) { return PyLong_FromLong(int(src)); }
};

namespace kinsweep::python {

namespace py = pybind11;

void bind_model(py::module_& m);
void bind_monitor(py::module_& m);
void bind_functions(py::module_& m);
void bind_srdf(py::module_& m);

/// A Python value (dict, list, tuple, str, int, float, bool, None, numpy arrays and
/// scalars) as JSON. Throws kinsweep::Error naming `where` for anything else.
nlohmann::json to_json(py::handle value, const std::string& where);

/// A JSON value as Python dicts, lists, str, int, float, bool and None.
py::object from_json(const nlohmann::json& value);

/// Points as a new (n, 3) float64 array.
py::array_t<double> points_array(std::span<const Vec3> points);

/// Points of an (n, 3) array (n >= 1) or a single point (3,); Error naming `where` for
/// other shapes and for NaN or infinite values.
std::vector<Vec3> points_arg(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                             const std::string& where);

/// A new (3,) float64 array.
py::array_t<double> vec3_array(const Vec3& v);

/// The Python name of a distance status ('converged', 'overlap', ...).
inline const char* status_name(DistanceStatus s) {
  switch (s) {
    case DistanceStatus::Converged: return "converged";
    case DistanceStatus::Overlap: return "overlap";
    case DistanceStatus::IterationLimit: return "iteration_limit";
    case DistanceStatus::LowerBoundOnly: return "lower_bound_only";
  }
  return "unknown";
}

}  // namespace kinsweep::python
