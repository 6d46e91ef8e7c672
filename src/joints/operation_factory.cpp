// Operation factory: names to JointOperation objects.
#include "kinsweep/joints/operation_factory.hpp"

#include <cctype>
#include <charconv>
#include <memory>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/location.hpp"
#include "kinsweep/joints/orientation.hpp"
#include "kinsweep/joints/prismatic.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "kinsweep/joints/vehicle.hpp"

namespace kinsweep {
namespace {

bool takes_n(const std::string& type) { return type == "circn"; }
bool takes_L(const std::string& type) { return type == "vehicle_circ" || type == "vehicle_circ_omni"; }

bool is_known(const std::string& type) {
  for (const std::string& t : operation_types())
    if (t == type) return true;
  return false;
}

std::string known_list() {
  std::string s;
  for (const std::string& t : operation_types()) s += (s.empty() ? "" : ", ") + t;
  return s;
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

}  // namespace

std::vector<std::string> operation_types() {
  return {"fixed",    "circ1",     "circ2",        "circn",          "trans1",
          "trans2",   "rot3d1",    "rot3d4",       "trans3d1",       "vehicle_x",
          "vehicle_circ", "vehicle_x_omni", "vehicle_circ_omni"};
}

OperationSpec parse_operation_spec(const std::string& text) {
  const std::string t = trim(text);
  const size_t colon = t.find(':');
  OperationSpec spec;
  spec.type = trim(t.substr(0, colon));
  const std::string what = "operation \"" + text + "\"";
  require(is_known(spec.type), what + ": unknown type (known: " + known_list() + ")");
  if (colon == std::string::npos) return spec;

  require(takes_n(spec.type) || takes_L(spec.type),
          what + ": type " + spec.type + " takes no parameter");
  const std::string arg = trim(t.substr(colon + 1));
  int value = 0;
  const auto [end, ec] = std::from_chars(arg.data(), arg.data() + arg.size(), value);
  require(!arg.empty() && ec == std::errc() && end == arg.data() + arg.size(),
          what + ": parameter must be an integer");
  if (takes_n(spec.type)) {
    require(value >= 2, what + ": circn needs n >= 2");
    spec.n = value;
  } else {
    require(value >= 1, what + ": " + spec.type + " needs L >= 1");
    spec.L = value;
  }
  return spec;
}

JointOperationPtr make_operation(const OperationSpec& spec, const Vec3& axis,
                                 std::optional<Interval> limits) {
  const std::string& type = spec.type;
  // Revolute capacity: one sub-arc holds any interval of width <= π.
  const int subarcs = limits ? revolute_subarcs(limits->width()) : 2;
  try {
    if (type == "fixed") return nullptr;
    if (type == "circ1") return std::make_shared<Circ1>(axis, subarcs);
    if (type == "circ2") return std::make_shared<Circ2>(axis, subarcs);
    if (type == "circn") return std::make_shared<CircN>(axis, spec.n, subarcs);
    if (type == "trans1") return std::make_shared<Trans1>(axis);
    if (type == "trans2") return std::make_shared<Trans2>(axis);
    if (type == "rot3d1") return std::make_shared<Rot3D1>();
    if (type == "rot3d4") return std::make_shared<Rot3D4>();
    if (type == "trans3d1") return std::make_shared<Trans3D1>();
    if (type == "vehicle_x") return std::make_shared<VehicleX>(1);
    if (type == "vehicle_x_omni") return std::make_shared<VehicleXOmni>(1);
    if (type == "vehicle_circ") return std::make_shared<VehicleCirc>(spec.L, 1);
    if (type == "vehicle_circ_omni") return std::make_shared<VehicleCircOmni>(spec.L, 1);
  } catch (const Error& e) {
    throw Error("operation type " + type + ": " + e.what());
  }
  throw Error("operation type \"" + type + "\": unknown (known: " + known_list() + ")");
}

}  // namespace kinsweep
