// The base of joint operations that sweep one point at a time: the built-ins with nothing
// to plan per motion (Rot3D1/4, Trans3D1, Vehicle_x and the omnidirectional vehicles), and
// user-defined types (docs/custom-joints.md).
#pragma once

#include <optional>
#include <vector>

#include "kinsweep/core/flop_count.hpp"
#include "kinsweep/joints/joint_operation.hpp"

namespace kinsweep {

/// A JointOperation given by its pointwise form. A type implements apply_point() (and
/// name, motion_kind, max_points; optionally transform_at, invert, point_flops); the
/// batch is apply_point() on every point of every task, then the fixed transform.
/// Registered (operation_registry.hpp), it works everywhere a built-in does.
class PointwiseOperation : public JointOperation {
 public:
  /// Eq. (6) for one point: writes the points of the SSCH that holds
  /// { X(q)·p_child : q ∈ Q } into out[0..count), in the joint frame, and returns the
  /// count (at most max_points()) and the radius.
  virtual PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const = 0;

  /// The flops of apply_point(motion, p_child) (core/flop_count.hpp), or empty (the
  /// default) when the type does not count them.
  virtual std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const {
    (void)motion, (void)p_child;
    return std::nullopt;
  }

  void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                   std::span<SweepTask> tasks) const final {
    for (SweepTask& t : tasks) {
      t.result = apply_each(t.in, t.out, [&](const Vec3& p, Vec3* o) { return apply_point(motion, p, o); });
      map_to_parent(X_parent_joint, t);
    }
  }

  /// point_flops() of every point, and the fixed transform of each point written.
  std::optional<double> flops(const JointMotion& motion, const Isometry* X_parent_joint,
                              std::span<const Vec3> in) const final {
    double total = 0.0;
    std::vector<Vec3> out(static_cast<std::size_t>(max_points()));
    for (const Vec3& p : in) {
      const std::optional<double> f = point_flops(motion, p);
      if (!f) return std::nullopt;
      total += *f;
      if (X_parent_joint) total += flop_cost::kTransform * apply_point(motion, p, out.data()).count;
    }
    return total;
  }
};

}  // namespace kinsweep
