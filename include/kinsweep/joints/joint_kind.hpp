// What kind of motion an abstract joint has: which JointMotion fields its operation reads.
#pragma once

namespace kinsweep {

/// Selects the JointMotion fields a joint's motion is given in, and so the operations
/// that may sweep it: an operation reads exactly one kind (JointOperation::motion_kind),
/// and a model refuses an operation whose kind differs from its joint's.
enum class JointKind { Fixed, Revolute, Prismatic, Location, Orientation, Vehicle, Custom };

inline const char* to_string(JointKind kind) {
  switch (kind) {
    case JointKind::Fixed: return "fixed";
    case JointKind::Revolute: return "revolute";
    case JointKind::Prismatic: return "prismatic";
    case JointKind::Location: return "location";
    case JointKind::Orientation: return "orientation";
    case JointKind::Vehicle: return "vehicle";
    case JointKind::Custom: return "custom";
  }
  return "unknown";
}

}  // namespace kinsweep
