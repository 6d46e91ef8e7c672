// Python objects <-> nlohmann::json, so that Python dicts reuse the STATE.json parser
// and the sweep JSON contract unchanged.
#include <cstdint>
#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "kinsweep/core/error.hpp"

namespace kinsweep::python {
namespace {

using json = nlohmann::json;

// Deeper nesting than any state document needs; guards against self-referencing lists.
constexpr int kMaxDepth = 64;

json convert(py::handle value, const std::string& where, int depth) {
  require(depth <= kMaxDepth, where + ": nested too deeply");
  if (value.is_none()) return nullptr;
  // bool before int: Python's bool is a subclass of int.
  if (PyBool_Check(value.ptr())) return value.cast<bool>();
  if (PyLong_Check(value.ptr())) {
    int overflow = 0;
    const long long i = PyLong_AsLongLongAndOverflow(value.ptr(), &overflow);
    if (overflow == 0) return static_cast<std::int64_t>(i);
    return value.cast<double>();
  }
  if (PyFloat_Check(value.ptr())) return value.cast<double>();
  if (PyUnicode_Check(value.ptr())) return value.cast<std::string>();
  if (PyDict_Check(value.ptr())) {
    json object = json::object();
    for (const auto& [key, item] : value.cast<py::dict>()) {
      require(PyUnicode_Check(key.ptr()), where + ": dictionary keys must be strings, got " +
                                              std::string(py::str(py::type::handle_of(key).attr("__name__"))));
      const std::string k = key.cast<std::string>();
      object[k] = convert(item, where + "." + k, depth + 1);
    }
    return object;
  }
  if (PyList_Check(value.ptr()) || PyTuple_Check(value.ptr())) {
    json array = json::array();
    std::size_t index = 0;
    for (const py::handle item : value)
      array.push_back(convert(item, where + "[" + std::to_string(index++) + "]", depth + 1));
    return array;
  }
  // numpy arrays and scalars (np.float64 is a float already; np.int64, np.bool_ and
  // arrays are not): their tolist() gives plain Python values.
  if (py::isinstance<py::array>(value) || py::hasattr(value, "dtype")) {
    if (py::hasattr(value, "tolist")) return convert(value.attr("tolist")(), where, depth + 1);
  }
  throw Error(where + ": unsupported value of type '" +
              std::string(py::str(py::type::handle_of(value).attr("__name__"))) + "'");
}

}  // namespace

json to_json(py::handle value, const std::string& where) { return convert(value, where, 0); }

py::object from_json(const json& value) {
  switch (value.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(value.get<bool>());
    case json::value_t::number_integer: return py::int_(value.get<std::int64_t>());
    case json::value_t::number_unsigned: return py::int_(value.get<std::uint64_t>());
    case json::value_t::number_float: return py::float_(value.get<double>());
    case json::value_t::string: return py::str(value.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list list(value.size());
      for (std::size_t i = 0; i < value.size(); ++i) list[i] = from_json(value[i]);
      return list;
    }
    case json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) dict[py::str(key)] = from_json(item);
      return dict;
    }
    default: return py::none();  // binary and discarded values never occur here
  }
}

py::array_t<double> points_array(std::span<const Vec3> points) {
  py::array_t<double> array({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  auto out = array.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) out(static_cast<py::ssize_t>(i), k) = points[i][k];
  return array;
}

py::array_t<double> vec3_array(const Vec3& v) {
  py::array_t<double> array(py::ssize_t{3});
  auto out = array.mutable_unchecked<1>();
  for (int k = 0; k < 3; ++k) out(k) = v[k];
  return array;
}

}  // namespace kinsweep::python
