// The base of joint operations that sweep one point at a time: the five built-ins with
// nothing to plan per motion, and user-defined types (docs/custom-joints.md).
#pragma once

#include "kinsweep/joints/joint_operation.hpp"

namespace kinsweep {

/// A JointOperation given by its pointwise form. A type implements apply_point() (and
/// name, motion_kind, max_points; optionally transform_at, invert, flops); the batch is
/// apply_point() on every point of every task, then the fixed transform. Registered
/// (operation_registry.hpp), it works everywhere a built-in does.
class PointwiseOperation : public JointOperation {
 public:
  /// Eq. (6) for one point: writes the points of the SSCH that holds
  /// { X(q)·p_child : q ∈ Q } into out[0..count), in the joint frame, and returns the
  /// count (at most max_points()) and the radius.
  virtual PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const = 0;

  void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                   std::span<SweepTask> tasks) const final {
    for (SweepTask& t : tasks) {
      t.result = apply_each(t.in, t.out, [&](const Vec3& p, Vec3* o) { return apply_point(motion, p, o); });
      map_to_parent(X_parent_joint, t);
    }
  }
};

}  // namespace kinsweep
