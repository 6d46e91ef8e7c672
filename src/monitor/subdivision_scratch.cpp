#include "kinsweep/monitor/subdivision_scratch.hpp"

#include <algorithm>

namespace kinsweep {

// Subdivision needs the point cap: without it a sub-box's sweep has no bounded cost, and
// its buffers would be as large as the largest uncapped volume.
SubdivisionScratch::SubdivisionScratch(const Model& model, const SweptVolumes& volumes, const WorkspaceOptions& options) {
  if (options.subdivision_boxes == 0 || options.max_points_per_volume == 0) return;
  cap = options.max_points_per_volume;
  const auto bodies = model.bodies();
  const auto pairs = model.pairs();
  std::size_t longest = 1;
  for (const BodyIndex b : indices<BodyIndex>(bodies.size())) longest = std::max(longest, model.body_path(b).size());
  for (const PairIndex p : indices<PairIndex>(pairs.size())) max_joints = std::max(max_joints, volumes.pair_level_a(p) + volumes.pair_level_b(p));
  max_boxes = options.subdivision_boxes;
  const auto boxes = static_cast<std::size_t>(max_boxes);
  q.assign(boxes * static_cast<std::size_t>(std::max(max_joints, 1)), Interval{});
  bound.assign(boxes, 0.0);
  depth.assign(boxes, 0);
  split.assign(boxes, -1);
  heap.assign(boxes, 0);
  result.assign(boxes, DistanceResult{});
  in_pair_frame.assign(boxes, 0);
  motions.assign(model.joints().size(), JointMotion{});
  joints.assign(static_cast<std::size_t>(std::max(max_joints, 1)), JointIndex());
  fields.assign(static_cast<std::size_t>(std::max(max_joints, 1)), &JointMotion::q);
  joint_slot.assign(model.joints().size(), -1);
  spread_a.assign(longest, 0.0);
  spread_b.assign(longest, 0.0);
  side.assign(static_cast<std::size_t>(std::max(max_joints, 1)), 0);
  level.assign(static_cast<std::size_t>(std::max(max_joints, 1)), 0);
  // Two volumes per box: enough when every box sweeps both sides (SubdivisionOptions::
  // reuse_chains false); reusing, a box adds one.
  levels = longest;
  volume_points.assign(2 * boxes * cap, Vec3::Zero());
  volume_count.assign(2 * boxes, 0);
  volume_radius.assign(2 * boxes, 0.0);
  volume_spread.assign(2 * boxes * longest, 0.0);
  box_volume.assign(2 * boxes, 0);
  entry.assign(cap, Vec3::Zero());
}

}  // namespace kinsweep
