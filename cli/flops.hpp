// Floating-point operation counts of the swept-volume step (sweep), counted
// analytically from the joint operations' implementations, for `kinsweep bench`.
//
// Convention (docs/performance.md, "Counting flops"): every +, −, ×, ÷, sqrt, sin, cos,
// tan and hypot counts 1, as written in the source (no common-subexpression credit);
// comparisons, min/max, abs, negation, floor/ceil and integer arithmetic count 0.
// Per output point of a joint 18 more for the fixed transform X_parent_joint (3×3
// mat-vec and translation); per reduced volume the cost of reduce_points; per volume
// its bounding sphere. The counts mirror the implementation, branch by branch; when it
// changes, so must they (the replay's point counts are checked against sweep()).
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "kinsweep/joints/joint_motion.hpp"
#include "kinsweep/joints/joint_operation.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/tree/workspace.hpp"

namespace kinsweep::cli {

/// Flops of one batch call op.apply_all(motion, in, ...) as sweep() makes it (the
/// built-in batch forms plan once per call, then work per point), and the points it
/// writes. `known` is false for operation types without a count (user types).
struct OperationFlops {
  double flops = 0.0;
  int points = 0;
  bool known = true;
};
OperationFlops operation_flops(const JointOperation& op, const JointMotion& motion, std::span<const Vec3> in);

/// Flops of reduce_points on points[0..count) with `cap` directions, replaying its
/// loops (which dropped points need a triangle distance, and which branch of it, depends
/// on the data).
double reduction_flops(const Vec3* points, std::size_t count, std::size_t cap);

struct SweepFlops {
  double total = 0.0;
  double operations = 0.0;   ///< joint operations
  double transforms = 0.0;   ///< fixed transforms, 18 per point
  double reductions = 0.0;   ///< reduce_points
  double bounds = 0.0;       ///< bounding_sphere of every volume (distance budget)
  double radii = 0.0;        ///< radius bookkeeping, 2 per volume
  std::size_t operation_inputs = 0;  ///< points fed to joint operations
  std::size_t points_out = 0;        ///< points written before reduction, over all volumes
  std::size_t reduced_volumes = 0;   ///< volumes that ran reduce_points
  /// Volumes swept with the operation's one-point variant (Circ1 for Circ2) because the
  /// full operation would exceed the point cap.
  std::size_t one_point_substitutions = 0;
  bool known = true;                 ///< every operation had a count
  std::string unknown_operation;     ///< the first one without
  /// Volumes whose replayed point count differs from the workspace's (0 when the
  /// replay matches what sweep() produced; only checked when `ws_check` is set).
  std::size_t mismatched_volumes = 0;
  /// Operation calls whose counted point number differs from what apply() wrote (0 when
  /// the counts mirror the implementation).
  std::size_t mismatched_operations = 0;
};

/// Replays step 2 for every body and level from the motions in `motions_ws` (after
/// compute_motions), counting flops: level 0 is the body's static shape (reduced once
/// at set-up, not counted), each further level applies the joint operation to every
/// point, transforms the outputs and reduces them to `cap` points (0: no cap). When
/// `ws_check` is set, also compares each replayed volume's point count with it.
SweepFlops count_sweep_flops(const Model& model, const Workspace& motions_ws, std::size_t cap,
                             const Workspace* ws_check = nullptr);

}  // namespace kinsweep::cli
