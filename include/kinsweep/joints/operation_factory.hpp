// Builds joint operations from their names, for loaders, the CLI and configuration.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/joints/joint_operation.hpp"

namespace kinsweep {

/// Which operation, and its parameters. `n` is read by "circn" (points per arc), `L`
/// by "vehicle_circ" and "vehicle_circ_omni" (segments per arc).
struct OperationSpec {
  std::string type;
  int n = 4;
  int L = 2;
};

/// Every type make_operation() accepts: "fixed", "circ1", "circ2", "circn", "trans1",
/// "trans2", "rot3d1", "rot3d4", "trans3d1", "vehicle_x", "vehicle_circ",
/// "vehicle_x_omni", "vehicle_circ_omni".
std::vector<std::string> operation_types();

/// Parses "circ2", "circn:6", "vehicle_circ:2" (type, then an optional ":<integer>"
/// for the parameter of circn / vehicle_circ / vehicle_circ_omni; surrounding spaces
/// are ignored). The inverse of JointOperation::name(). Throws Error naming the string
/// for an unknown type, a parameter on a type that takes none, or a malformed or
/// invalid parameter (n < 2, L < 1).
OperationSpec parse_operation_spec(const std::string& text);

/// The operation for `spec`. `axis` is the unit joint axis (read by the revolute and
/// prismatic types only). `limits` are the joint's coordinate limits, which size the
/// revolute operations' sub-arc capacity: no limits or a range wider than π -> 2
/// sub-arcs (enough for any interval, a full turn included), otherwise 1. The vehicle
/// types get capacity 1 (the paper's point counts; larger heading changes fall back
/// to a conservative ball, see vehicle.hpp). "fixed" returns nullptr (no motion).
/// Throws Error naming the type for an unknown type or invalid parameters (n < 2,
/// L < 1, a zero, non-finite or non-unit axis for the axis types).
JointOperationPtr make_operation(const OperationSpec& spec, const Vec3& axis,
                                 std::optional<Interval> limits = std::nullopt);

}  // namespace kinsweep
