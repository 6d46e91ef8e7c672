// The one interface a joint type implements: eq. (5)-(6) of the paper.
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "kinsweep/core/types.hpp"
#include "kinsweep/joints/joint_kind.hpp"
#include "kinsweep/joints/joint_motion.hpp"

namespace kinsweep {

/// Output of one operation on one point: `count` points written and the radius r.
struct PointSweep {
  int count = 0;
  double radius = 0.0;
};

/// One point set of a batch (apply_batch): the sweep applies one joint's motion to the
/// volumes of every body below the joint at once.
struct SweepTask {
  std::span<const Vec3> in;
  Vec3* out = nullptr;
  PointSweep result;
};

/// Receives what JointOperation::differentiate() finds for a block of input points, for
/// the swept-distance Jacobians (docs/jacobians.md#swept-distances): every point written
/// with its derivatives in its input point p (child frame) and in the motion's interval
/// ends q.lo, q.hi, and every input point's radius with the same derivatives. Points and
/// derivatives are in the parent frame when X_parent_joint is given.
class SweepDerivativeSink {
 public:
  /// Output `x` of input point `input` (written in sweep_batch()'s order): ∂x/∂p, ∂x/∂q.lo
  /// and ∂x/∂q.hi.
  virtual void point(std::size_t input, const Vec3& x, const Mat3& d_p, const Vec3& d_lo, const Vec3& d_hi) = 0;
  /// Input point `input`'s radius r with ∂r/∂p, ∂r/∂q.lo, ∂r/∂q.hi. `smooth_in_p` false: r has
  /// a kink in p there (a point on a revolute axis, whose distance ρ from it is not
  /// differentiable at 0), so ∂r/∂p holds only for a p that does not move.
  virtual void radius(std::size_t input, double r, const Vec3& d_p, double d_lo, double d_hi, bool smooth_in_p) = 0;

 protected:
  ~SweepDerivativeSink() = default;
};

/// Whether JointOperation::differentiate() gave the derivatives.
enum class SweepDerivative {
  Defined,     ///< every output is differentiable at the motion
  Kink,        ///< the motion is on a boundary between two forms of the output (a zero-width
               ///< interval, a change in the number of sub-arcs): one-sided derivatives only
  Unsupported  ///< the operation gives no derivatives (the default)
};

/// Applies `one(p, out)` (-> PointSweep) to every point of `in`, the outputs of each
/// point written after those of the previous one: the batch loop shared by every
/// apply_all(). Returns the total count and the largest radius.
template <class OnePoint>
PointSweep apply_each(std::span<const Vec3> in, Vec3* out, OnePoint&& one) {
  PointSweep total;
  for (const Vec3& p : in) {
    const PointSweep r = one(p, out + total.count);
    total.count += r.count;
    total.radius = std::max(total.radius, r.radius);
  }
  return total;
}

/// OP_X(a, Q, p) -> (r; p^1..p^L), eq. (6).
///
/// Contract (eq. (5)): for every q in the motion set Q described by `motion`,
/// X(a, q)·p_child lies in V(r; out[0..count)). `p_child` is in the moving child
/// frame C_i; the points written are in the joint's unmoved frame C_{i*}. The
/// parameters a (axis, L, ...) are members of the implementing object.
///
/// A type implements one sweep, sweep_batch(); apply(), apply_all() and apply_batch()
/// are forms of it. Types that work a point at a time derive from PointwiseOperation
/// (pointwise_operation.hpp) instead. Implementations must not allocate, must be
/// deterministic, and must write at most max_points() points per input point.
/// Thread-safe: every member is const and keeps no state.
class JointOperation {
 public:
  virtual ~JointOperation() = default;

  /// Short identifier, e.g. "circ2" or "vehicle_circ:2": the spec string the registry
  /// (operation_registry.hpp) builds this operation from.
  virtual std::string name() const = 0;

  /// The joint kind whose motion fields this operation reads (Revolute: JointMotion::q
  /// as an angle; Location: translation and position_error; ...). ModelBuilder refuses
  /// the operation on a joint of any other kind: it would read fields that kind never
  /// sets and return the point unmoved, which is not conservative. User operations on
  /// joints whose kinematics the tree does not know declare JointKind::Custom.
  virtual JointKind motion_kind() const = 0;

  /// Whether the operation sweeps a vehicle's travel direction JointMotion::phi (the
  /// omnidirectional vehicles). One that does not sweeps travel along the heading only, so
  /// the cycle refuses a state that gives its joint a phi other than [0, 0]
  /// (StateError::UnsupportedMotion): the volumes would miss the sideways travel.
  virtual bool sweeps_travel_direction() const { return false; }

  /// Whether the operation covers travel in the directions `phi`: any for one that sweeps
  /// the travel direction, only straight ahead (phi = [0, 0]) for the others.
  bool covers_travel(const Interval& phi) const {
    return (phi.lo == 0.0 && phi.hi == 0.0) || sweeps_travel_direction();
  }

  /// Upper bound on the points apply() writes for one input point.
  virtual int max_points() const = 0;

  /// The one sweep: for every task, every point of `in` swept through `motion`, the
  /// outputs of point k written right after those of point k-1 (at most
  /// in.size()·max_points() in all), the task's result the total count and the largest
  /// radius. With X_parent_joint set, every point written is then mapped by it into the
  /// parent frame (the form the tree's sweep calls); null leaves them in the joint frame.
  /// Planned types do the per-motion work (trigonometry of the interval) once per call,
  /// and may fold X_parent_joint into their maps (equal up to rounding).
  virtual void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                           std::span<SweepTask> tasks) const = 0;

  /// The joint's transform X(q) at coordinate q (the child frame in the joint frame), for
  /// the one-coordinate kinds: what frame poses, drawings and Jacobians place the child
  /// with. Empty (the default) when the operation does not know it; a Custom joint then
  /// has no pose at a configuration. It must agree with apply(): X(q)·p lies in the
  /// volume apply() writes for the motion q = [q, q] (tests/joints/batch_contract_test.cpp).
  virtual std::optional<Isometry> transform_at(double q) const {
    (void)q;
    return std::nullopt;
  }

  /// An operation for the same joint and motion set that writes at most one point per
  /// input point (Circ1 for the revolute operations), or null. The sweep switches to it
  /// when a volume would otherwise exceed its point cap (WorkspaceOptions): points then
  /// stop multiplying, at the cost of a larger radius.
  virtual const JointOperation* one_point_variant() const { return nullptr; }

  /// Rewrites `motion` into the motion set of the inverse transforms,
  /// {X(q)^-1 : q ∈ Q}, and returns true when this operation covers that set under
  /// the rewritten motion; false (the default) when it cannot. The sweep uses it to
  /// carry a body fixed in a pair's common frame up through the joint instead of the
  /// other body down (WorkspaceOptions::lift_fixed_bodies).
  virtual bool invert(JointMotion& motion) const {
    (void)motion;
    return false;
  }

  /// The flops of sweep_batch() on one task of the points `in` under `motion`, with or
  /// without X_parent_joint, counted by the type next to its code under the convention
  /// of core/flop_count.hpp; empty (the default) when the type does not count them.
  /// `kinsweep bench` sums them over the calls the sweep makes (SweptVolumes::count_flops).
  /// Not for the cycle: it may allocate.
  virtual std::optional<double> flops(const JointMotion& motion, const Isometry* X_parent_joint,
                                      std::span<const Vec3> in) const {
    (void)motion, (void)X_parent_joint, (void)in;
    return std::nullopt;
  }

  /// The points sweep_batch() writes for the points `in` (in its order, mapped by
  /// X_parent_joint when given, equal to it up to rounding), with their derivatives and
  /// the radii's, given to `sink`. For the swept-distance Jacobians, not the cycle.
  /// Operations whose motion is not JointMotion::q return Unsupported (the default) and
  /// give nothing.
  virtual SweepDerivative differentiate(const JointMotion& motion, const Isometry* X_parent_joint,
                                        std::span<const Vec3> in, SweepDerivativeSink& sink) const {
    (void)motion, (void)X_parent_joint, (void)in, (void)sink;
    return SweepDerivative::Unsupported;
  }

  /// One point: sweep_batch() of one task of one point, in the joint frame.
  PointSweep apply(const JointMotion& motion, const Vec3& p_child, Vec3* out) const {
    return apply_all(motion, std::span<const Vec3>(&p_child, 1), out);
  }

  /// One point set: sweep_batch() of one task, in the joint frame.
  PointSweep apply_all(const JointMotion& motion, std::span<const Vec3> in, Vec3* out) const {
    SweepTask task{in, out, {}};
    sweep_batch(motion, nullptr, std::span<SweepTask>(&task, 1));
    return task.result;
  }

  /// Many point sets under one motion, in the joint frame.
  void apply_batch(const JointMotion& motion, std::span<SweepTask> tasks) const {
    sweep_batch(motion, nullptr, tasks);
  }

 protected:
  /// Maps the points a task wrote by X_parent_joint, when given: the last step of a
  /// sweep_batch() that does not fold the transform into its maps.
  static void map_to_parent(const Isometry* X_parent_joint, SweepTask& task) {
    if (!X_parent_joint) return;
    for (int l = 0; l < task.result.count; ++l) task.out[l] = *X_parent_joint * task.out[l];
  }
};

using JointOperationPtr = std::shared_ptr<const JointOperation>;

}  // namespace kinsweep
