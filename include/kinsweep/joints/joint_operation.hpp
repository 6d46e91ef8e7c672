// The one interface a joint type implements: eq. (5)-(6) of the paper.
#pragma once

#include <memory>
#include <string>

#include "kinsweep/core/types.hpp"
#include "kinsweep/joints/joint_motion.hpp"

namespace kinsweep {

/// Output of one operation on one point: `count` points written and the radius r.
struct PointSweep {
  int count = 0;
  double radius = 0.0;
};

/// OP_X(a, Q, p) -> (r; p^1..p^L), eq. (6).
///
/// Contract (eq. (5)): for every q in the motion set Q described by `motion`,
/// X(a, q)·p_child lies in V(r; out[0..count)). `p_child` is in the moving child
/// frame C_i; the points written are in the joint's unmoved frame C_{i*}. The
/// parameters a (axis, L, ...) are members of the implementing object.
///
/// Implementations must not allocate, must be deterministic, and must write at
/// most max_points() points. Thread-safe: apply() is const and keeps no state.
class JointOperation {
 public:
  virtual ~JointOperation() = default;

  /// Short identifier, e.g. "circ2" or "vehicle_circ".
  virtual std::string name() const = 0;

  /// Upper bound on the points apply() writes for one input point.
  virtual int max_points() const = 0;

  virtual PointSweep apply(const JointMotion& motion, const Vec3& p_child, Vec3* out) const = 0;
};

using JointOperationPtr = std::shared_ptr<const JointOperation>;

}  // namespace kinsweep
