// The registry of operation types: the built-ins, listed once, and user types.
#include "kinsweep/joints/operation_registry.hpp"

#include <cctype>
#include <charconv>
#include <deque>
#include <memory>
#include <mutex>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/location.hpp"
#include "kinsweep/joints/orientation.hpp"
#include "kinsweep/joints/prismatic.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "kinsweep/joints/vehicle.hpp"

namespace kinsweep {
namespace {

// Revolute capacity: one sub-arc holds any interval of width <= π.
int subarcs(std::optional<Interval> limits) { return limits ? revolute_subarcs(limits->width()) : 2; }

// An axis type's factory: the operation of class Op on the joint's axis.
template <class Op>
OperationType axis_type(std::string name, JointKind kind) {
  return {std::move(name), kind, OperationParameter::None,
          [](const OperationSpec&, const Vec3& axis, std::optional<Interval>) -> JointOperationPtr {
            return std::make_shared<Op>(axis);
          }};
}

// An axis-free type's factory.
template <class Op>
OperationType free_type(std::string name, JointKind kind) {
  return {std::move(name), kind, OperationParameter::None,
          [](const OperationSpec&, const Vec3&, std::optional<Interval>) -> JointOperationPtr {
            return std::make_shared<Op>();
          }};
}

std::deque<OperationType> built_ins() {
  using K = JointKind;
  using P = OperationParameter;
  using Limits = std::optional<Interval>;
  std::deque<OperationType> t;
  t.push_back({"fixed", K::Fixed, P::None, [](const OperationSpec&, const Vec3&, Limits) { return JointOperationPtr(); }});
  t.push_back({"circ1", K::Revolute, P::None, [](const OperationSpec&, const Vec3& axis, Limits limits) -> JointOperationPtr {
                 return std::make_shared<Circ1>(axis, subarcs(limits));
               }});
  t.push_back({"circ2", K::Revolute, P::None, [](const OperationSpec&, const Vec3& axis, Limits limits) -> JointOperationPtr {
                 return std::make_shared<Circ2>(axis, subarcs(limits));
               }});
  t.push_back({"circn", K::Revolute, P::ArcPoints, [](const OperationSpec& s, const Vec3& axis, Limits limits) -> JointOperationPtr {
                 return std::make_shared<CircN>(axis, s.n, subarcs(limits));
               }});
  t.push_back(axis_type<Trans1>("trans1", K::Prismatic));
  t.push_back(axis_type<Trans2>("trans2", K::Prismatic));
  t.push_back(free_type<Rot3D1>("rot3d1", K::Orientation));
  t.push_back(free_type<Rot3D4>("rot3d4", K::Orientation));
  t.push_back(free_type<Trans3D1>("trans3d1", K::Location));
  t.push_back({"vehicle_x", K::Vehicle, P::None, [](const OperationSpec&, const Vec3&, Limits) -> JointOperationPtr {
                 return std::make_shared<VehicleX>(1);
               }});
  t.push_back({"vehicle_circ", K::Vehicle, P::Segments, [](const OperationSpec& s, const Vec3&, Limits) -> JointOperationPtr {
                 return std::make_shared<VehicleCirc>(s.L, 1);
               }});
  t.push_back({"vehicle_x_omni", K::Vehicle, P::None, [](const OperationSpec&, const Vec3&, Limits) -> JointOperationPtr {
                 return std::make_shared<VehicleXOmni>(1);
               }});
  t.push_back({"vehicle_circ_omni", K::Vehicle, P::Segments, [](const OperationSpec& s, const Vec3&, Limits) -> JointOperationPtr {
                 return std::make_shared<VehicleCircOmni>(s.L, 1);
               }});
  return t;
}

// A deque: entries stay where they are as user types are appended, so references that
// operation_type() returned stay valid.
struct Registry {
  std::mutex mutex;
  std::deque<OperationType> types = built_ins();
};

Registry& registry() {
  static Registry r;
  return r;
}

const OperationType* find(Registry& r, const std::string& name) {
  for (const OperationType& t : r.types)
    if (t.name == name) return &t;
  return nullptr;
}

std::string with_parameter(const OperationType& t) {
  switch (t.parameter) {
    case OperationParameter::ArcPoints: return t.name + ":N";
    case OperationParameter::Segments: return t.name + ":L";
    case OperationParameter::None: break;
  }
  return t.name;
}

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name)
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_'))
      return false;
  return true;
}

}  // namespace

void register_operation_type(OperationType type) {
  const std::string what = "operation type '" + type.name + "'";
  require(valid_name(type.name), what + ": a name is lower case letters, digits and '_'");
  require(static_cast<bool>(type.make), what + ": no factory");
  require(type.kind != JointKind::Fixed, what + ": a registered type must sweep a moving joint");
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  require(find(r, type.name) == nullptr, what + ": already registered");
  r.types.push_back(std::move(type));
}

const OperationType& operation_type(const std::string& name) {
  Registry& r = registry();
  {
    const std::lock_guard<std::mutex> lock(r.mutex);
    if (const OperationType* t = find(r, name)) return *t;
  }
  throw Error("unknown operation type '" + name + "' (known: " + operation_type_list() + ")");
}

std::vector<std::string> operation_types() {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const OperationType& t : r.types) names.push_back(t.name);
  return names;
}

std::string operation_type_list(std::optional<JointKind> kind) {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::string s;
  for (const OperationType& t : r.types)
    if (kind ? t.kind == *kind : t.kind != JointKind::Fixed) s += (s.empty() ? "" : ", ") + with_parameter(t);
  return s;
}

JointKind operation_joint_kind(const std::string& type) { return operation_type(type).kind; }

OperationSpec parse_operation_spec(const std::string& text) {
  const std::string t = trim(text);
  const size_t colon = t.find(':');
  OperationSpec spec;
  spec.type = trim(t.substr(0, colon));
  const std::string what = "operation \"" + text + "\"";
  const OperationType* type = nullptr;
  try {
    type = &operation_type(spec.type);
  } catch (const Error& e) {
    throw Error(what + ": " + e.what());
  }
  if (colon == std::string::npos) return spec;

  require(type->parameter != OperationParameter::None, what + ": type " + spec.type + " takes no parameter");
  const std::string arg = trim(t.substr(colon + 1));
  int value = 0;
  const auto [end, ec] = std::from_chars(arg.data(), arg.data() + arg.size(), value);
  require(!arg.empty() && ec == std::errc() && end == arg.data() + arg.size(),
          what + ": parameter must be an integer");
  if (type->parameter == OperationParameter::ArcPoints) {
    require(value >= 2, what + ": " + spec.type + " needs n >= 2");
    spec.n = value;
  } else {
    require(value >= 1, what + ": " + spec.type + " needs L >= 1");
    spec.L = value;
  }
  return spec;
}

JointOperationPtr make_operation(const OperationSpec& spec, const Vec3& axis, std::optional<Interval> limits) {
  const OperationType& type = operation_type(spec.type);
  JointOperationPtr op;
  try {
    op = type.make(spec, axis, limits);
  } catch (const Error& e) {
    throw Error("operation type " + spec.type + ": " + e.what());
  }
  if (type.kind == JointKind::Fixed) return nullptr;
  require(op != nullptr, "operation type " + spec.type + ": its factory built no operation");
  // The kind is the registry's promise to the loaders: hold every factory to it.
  require(op->motion_kind() == type.kind, "operation type " + spec.type + ": registered for " +
                                              to_string(type.kind) + " joints, but its operation sweeps " +
                                              to_string(op->motion_kind()) + " motion");
  return op;
}

}  // namespace kinsweep
