// Preallocated boxes for subdividing one pair's joint intervals (monitor/subdivision.hpp):
// per-cycle data of the monitor, sized once for WorkspaceOptions::subdivision_boxes.
#pragma once

#include <cstddef>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/joints/joint_motion.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/tree/swept_volumes.hpp"

namespace kinsweep {

struct SubdivisionScratch {
  /// No boxes: no subdivision.
  SubdivisionScratch() = default;
  /// Sized for `options.subdivision_boxes` boxes of any pair of `model` (none without them,
  /// or without a point cap: a sub-box's sweep would have no bounded cost).
  SubdivisionScratch(const Model& model, const SweptVolumes& volumes, const WorkspaceOptions& options);

  int max_boxes = 0;   ///< sub-boxes one pair may be split into
  int max_joints = 0;  ///< joints on a pair's two chains, at most
  std::vector<Interval> q;             ///< box b's interval of candidate k: q[b·max_joints + k]
  std::vector<double> bound;           ///< per box: certified lower bound of the pair's distance
  std::vector<int> depth, split, heap;  ///< per box: halvings, candidate to split next (-1: none); open boxes
  std::vector<DistanceResult> result;  ///< per box
  std::vector<unsigned char> in_pair_frame;  ///< per box: result is in the pair's frame (a lifted check)
  std::vector<JointMotion> motions;    ///< the cycle's motions with one box's intervals
  std::vector<JointIndex> joints;      ///< the pair's candidates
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
