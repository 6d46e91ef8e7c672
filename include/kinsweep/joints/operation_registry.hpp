// The one list of joint operation types: each name with the joint kind it sweeps, the
// parameter it takes and its factory. The URDF mapping, the YAML model file, the command
// line and their error messages all read it; user types registered here work in all of them.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/joints/joint_kind.hpp"
#include "kinsweep/joints/joint_operation.hpp"

namespace kinsweep {

/// Which operation, and its parameters. `n` is read by types taking ArcPoints (circn:
/// points per arc), `L` by types taking Segments (vehicle_circ, vehicle_circ_omni:
/// segments per arc).
struct OperationSpec {
  std::string type;
  int n = 4;
  int L = 2;
};

/// The integer a type takes after a colon ("circn:6", "vehicle_circ:2").
enum class OperationParameter {
  None,
  ArcPoints,  ///< OperationSpec::n, at least 2
  Segments,   ///< OperationSpec::L, at least 1
};

/// One registered type.
struct OperationType {
  std::string name;  ///< lower case letters, digits and '_'
  /// The kind of joint it sweeps: the kind of every operation make() builds
  /// (JointOperation::motion_kind). Fixed for "fixed" alone, which builds no operation.
  JointKind kind = JointKind::Custom;
  OperationParameter parameter = OperationParameter::None;
  /// Builds the operation. `axis` is the joint's unit axis (read by axis kinds only);
  /// `limits` its coordinate limits, if any. Throws Error for invalid parameters.
  std::function<JointOperationPtr(const OperationSpec& spec, const Vec3& axis, std::optional<Interval> limits)> make;
};

/// Adds a user type (docs/custom-joints.md), after the built-ins. Call it at start-up,
/// before models are loaded; it is thread-safe but does not belong in a cycle. Throws Error
/// for an invalid or already registered name, a missing factory, or the Fixed kind.
void register_operation_type(OperationType type);

/// The registered type `name`. Throws Error naming it and listing the known ones.
const OperationType& operation_type(const std::string& name);

/// Every registered name, the built-ins first: "fixed", "circ1", "circ2", "circn",
/// "trans1", "trans2", "rot3d1", "rot3d4", "trans3d1", "vehicle_x", "vehicle_circ",
/// "vehicle_x_omni", "vehicle_circ_omni", then user types in registration order.
std::vector<std::string> operation_types();

/// The names of the types for joints of `kind` (every moving kind without one), as a
/// command's help or an error lists them: "circ1, circ2, circn:N".
std::string operation_type_list(std::optional<JointKind> kind = std::nullopt);

/// The joint kind a type serves (operation_type(type).kind). Throws as operation_type.
JointKind operation_joint_kind(const std::string& type);

/// Parses "circ2", "circn:6", "vehicle_circ:2" (a registered type, then ":<integer>" for
/// one that takes a parameter; surrounding spaces are ignored). The inverse of
/// JointOperation::name(). Throws Error naming the string for an unknown type, a
/// parameter on a type that takes none, or a malformed or invalid parameter (n < 2, L < 1).
OperationSpec parse_operation_spec(const std::string& text);

/// The operation for `spec`, from its type's factory. For the built-in revolute types,
/// `limits` size the sub-arc capacity: no limits or a range wider than π -> 2 sub-arcs
/// (enough for any interval, a full turn included), otherwise 1; the vehicle types get
/// capacity 1 (the paper's point counts; larger heading changes fall back to a
/// conservative ball, see vehicle.hpp). "fixed" returns nullptr (no motion). Throws Error
/// naming the type for an unknown type, invalid parameters (n < 2, L < 1, a zero,
/// non-finite or non-unit axis for the axis types), or a factory whose operation sweeps
/// another kind than its type declares.
JointOperationPtr make_operation(const OperationSpec& spec, const Vec3& axis,
                                 std::optional<Interval> limits = std::nullopt);

}  // namespace kinsweep
