// One body's swept volume down its path under motions other than the cycle's: the
// volumes of a sub-box of the joint intervals (monitor/subdivision.hpp). The same
// composition as sweep() (eq. (7)), one body at a time, into preallocated buffers.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "kinsweep/core/index.hpp"
#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/joints/joint_motion.hpp"
#include "kinsweep/joints/joint_operation.hpp"

namespace kinsweep {

class Model;
class SweptVolumes;

/// What a sweep applies to `count` points under a cap of `cap` points (0: none): over
/// the cap, the operation's one-point variant (Circ1 for Circ2), which costs less
/// tightness than dropping points after.
const JointOperation& swept_operation(const JointOperation& op, std::size_t count, std::size_t cap);

/// PointReducer::HullBound for the sweep's reductions: |x − y| for the nearest point y of
/// conv(kept) that GJK finds (a convex combination of kept points, so an upper bound
/// whatever GJK's status), padded for rounding; `state` is the warm-start direction.
double reduction_hull_bound(void* state, const Vec3& x, std::span<const Vec3> kept);

class ChainSweep {
 public:
  ChainSweep() = default;
  /// Buffers for volumes of up to `capacity` points (before reduction), reduced to `cap`.
  /// `hull_queries` and `fill` as the volumes' (WorkspaceOptions::reduction_hull_queries,
  /// fill_on_demand).
  ChainSweep(std::size_t capacity, std::size_t cap, int hull_queries = 0, bool fill = false);

  /// Body `body`'s volume at `level` of its path (its frame is path[level]), swept from
  /// its level-0 volume in `ws` under `motions` (one per joint of the model), into buffer
  /// `which` (0 or 1: the two sides of a pair). With `spread`, spread[l] receives how far
  /// the joint between levels l and l+1 moves the volume: interval width × farthest
  /// point from the axis for a revolute joint, the width for a prismatic one; for a
  /// vehicle, the width of its part of the arcs × the path of its farthest point ρ from
  /// the z axis (max|s| + max|α|·ρ); 0 for the others. The view is valid until the next
  /// sweep into the same buffer. Never allocates. A vehicle travelling in a direction
  /// phi != 0 that its operation does not sweep gives the unbounded volume.
  /// A ChainSweep without buffers (default-constructed: SweptVolumes without subdivision)
  /// returns an empty view of infinite radius, which any distance query reads as contact.
  SschView sweep(const Model& model, const SweptVolumes& ws, BodyIndex body, int level, std::span<const JointMotion> motions,
                 int which, double* spread = nullptr);
  /// The same from `v`, a volume of `body` at `from_level` (it must fit the buffers),
  /// down to `to_level`: the rest of a chain whose first levels are already swept.
  /// `spread` (when given) is indexed by level as in sweep(). `chain_end` false: to_level
  /// is not where the volume is used (a part of a longer sweep), so its reduction is not
  /// filled, as an intermediate level of the whole sweep is not. Never allocates.
  SschView sweep_from(const Model& model, BodyIndex body, SschView v, int from_level, int to_level,
                      std::span<const JointMotion> motions, int which, double* spread = nullptr, bool chain_end = true);

 private:
  std::size_t cap_ = 0;
  bool fill_ = false;
  std::vector<Vec3> buffer_[2][2];  // per side, ping-pong
  PointReducer reducer_{0, 0};
};

}  // namespace kinsweep
