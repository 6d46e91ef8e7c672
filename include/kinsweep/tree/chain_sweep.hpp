// One body's swept volume down its path under motions other than the cycle's: the
// volumes of a sub-box of the joint intervals (monitor/subdivision.hpp). The same
// composition as sweep() (eq. (7)), one body at a time, into preallocated buffers.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "kinsweep/distance/ssch_distance.hpp"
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
  /// the z axis (max|s| + max|α|·ρ) where splits_vehicle_arcs(), else the heading change's
  /// width × ρ; 0 for the others. The view is valid until the next sweep into the same
  /// buffer. Never allocates.
  /// A ChainSweep without buffers (default-constructed: SweptVolumes without subdivision)
  /// returns an empty view of infinite radius, which any distance query reads as contact.
  SschView sweep(const Model& model, const SweptVolumes& ws, int body, int level, std::span<const JointMotion> motions,
                 int which, double* spread = nullptr);
  /// The same from `v`, a volume of `body` at `from_level` (it must fit the buffers),
  /// down to `to_level`: the rest of a chain whose first levels are already swept.
  /// `spread` (when given) is indexed by level as in sweep(). `chain_end` false: to_level
  /// is not where the volume is used (a part of a longer sweep), so its reduction is not
  /// filled, as an intermediate level of the whole sweep is not. Never allocates.
  SschView sweep_from(const Model& model, int body, SschView v, int from_level, int to_level,
                      std::span<const JointMotion> motions, int which, double* spread = nullptr, bool chain_end = true);

 private:
  std::size_t cap_ = 0;
  bool fill_ = false;
  std::vector<Vec3> buffer_[2][2];  // per side, ping-pong
  PointReducer reducer_{0, 0};
};

/// Preallocated boxes for subdividing one pair's joint intervals (monitor/subdivision.hpp):
/// sized by the SweptVolumes for WorkspaceOptions::subdivision_boxes.
struct SubdivisionScratch {
  int max_boxes = 0;   ///< sub-boxes one pair may be split into
  int max_joints = 0;  ///< joints on a pair's two chains, at most
  std::vector<Interval> q;             ///< box b's interval of candidate k: q[b·max_joints + k]
  std::vector<double> bound;           ///< per box: certified lower bound of the pair's distance
  std::vector<int> depth, split, heap;  ///< per box: halvings, candidate to split next (-1: none); open boxes
  std::vector<DistanceResult> result;  ///< per box
  std::vector<unsigned char> in_pair_frame;  ///< per box: result is in the pair's frame (a lifted check)
  std::vector<JointMotion> motions;    ///< the cycle's motions with one box's intervals
  std::vector<int> joints;             ///< the pair's candidates (joint indices)
  std::vector<Interval JointMotion::*> fields;  ///< per candidate: the interval a box sets
  std::vector<int> side, level;        ///< per candidate: its chain (0: a, 1: b) and level there
  /// The boxes' volumes (WorkspaceOptions::max_points_per_volume points each): a box
  /// refers to one per side, a child shares its parent's for the side it does not split.
  std::size_t cap = 0, levels = 0;     ///< points per volume; spreads per volume (the longest path)
  std::vector<Vec3> volume_points;     ///< volume v's points: [v·cap, v·cap + volume_count[v])
  std::vector<std::size_t> volume_count;
  std::vector<double> volume_radius;
  std::vector<double> volume_spread;   ///< volume v's spreads per level: [v·levels, (v+1)·levels)
  std::vector<int> box_volume;         ///< per box and side: box_volume[2·box + side]
  std::vector<Vec3> entry;             ///< the volume entering the split joint (cap points)
  std::vector<int> joint_slot;         ///< per joint of the model: its candidate index, -1
  std::vector<double> spread_a, spread_b;  ///< per level of the two chains
};

}  // namespace kinsweep
