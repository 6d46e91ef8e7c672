// Certified refinement of a stopping pair by subdivision of its joint intervals: the
// motion box of the joints on the pair's two chains is split into sub-boxes, each swept
// alone; the pair's distance is the minimum over the sub-boxes. Conservative by
// construction (the sub-boxes cover the box), and as the boxes shrink it approaches the
// distance of the exact swept sets. Proof and figures: docs/subdivision.md.
#pragma once

#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"

namespace kinsweep {

struct SubdivisionOptions {
  static constexpr int kDefaultBoxes = 64;
  /// Most sub-boxes one pair is split into (at most WorkspaceOptions::subdivision_boxes);
  /// 0: no subdivision.
  int max_boxes = 0;
  /// Most sub-boxes swept over all pairs of one cycle: a deterministic bound on the
  /// extra cost of a stopping cycle. -1: no limit but max_boxes per pair.
  int max_boxes_per_cycle = 32;
  /// Most halvings of one box (a joint interval halves per level).
  int max_depth = 24;
  /// Revolute [rad], prismatic [m] and heading [rad] intervals narrower than this are not split.
  double min_width = 1e-6;
  /// A split box's halves re-sweep only the chain that holds the split joint, from the
  /// volume entering that joint (the levels below it, and the other chain, are the
  /// parent's). The volumes are bit-identical to sweeping every box whole (false), at a
  /// fraction of the cost.
  bool reuse_chains = true;
  /// A lifted pair's sub-box that splits only joints below the pair's frame (the arm, not
  /// the mobile base) is first checked in that frame, against the lifted obstacle and its
  /// pieces: the moving chain then stops below the base, whose operation and reduction
  /// cost most of a sub-box. Only a box that check leaves at or below the safety distance
  /// is swept on to the common frame, keeping the larger bound (docs/subdivision.md#lifted-pairs).
  /// With reuse_chains only.
  bool lifted_frame = true;
  /// With lifted_frame: the unsplit box too is first checked in the pair's frame against
  /// the lifted obstacle and its pieces, and is certified there when that clears it; when
  /// it does not and the box cannot be split (box_limit < 3), the result is that bound,
  /// uncertified, without the sweep on to the common frame. The cycle has already done
  /// this check for its own motions; a caller that sets other motions (speed scaling's pair
  /// checks) has not, and needs ws's lifted obstacles to cover its motions
  /// (docs/speed-scaling.md#pair-checks).
  bool lifted_root = false;
};

/// What the subdivision of one pair found.
struct SubdivisionResult {
  /// Certified lower bound of the pair's distance over the whole box: the minimum over
  /// the sub-boxes of each one's bound (at least its enclosing boxes' bounds, which hold
  /// for it too), so it never decreases as boxes are split.
  double lower_bound = 0.0;
  DistanceResult distance;  ///< of the sub-box that attains it, in the common frame unless
                            ///< in_pair_frame (its lower_bound may be below `lower_bound`: an
                            ///< enclosing box's is larger)
  int boxes = 0;            ///< sub-boxes swept (the unsplit box counts as one)
  int depth = 0;            ///< most halvings of a sub-box
  bool certified = false;   ///< every sub-box is farther than the safety distance
  /// `distance` is in the pair's frame (Workspace::pair_frame), from a box certified there
  /// (SubdivisionOptions::lifted_frame), not in the common frame.
  bool in_pair_frame = false;
};

/// Splits pair `pair`'s motion box (from ws.motions(), after sweep()) into at most
/// `box_limit` sub-boxes, smallest bound first, splitting each box's joint that moves its
/// volume most (interval width × reach), until every sub-box is farther than `safety`
/// (certified), a box cannot be split (max_depth, min_width, no moving 1-DOF joint), the
/// limit is reached, or clock_us() passes deadline_us (read before each split; null:
/// steady_clock). A vehicle splits the part of its braking arcs (vehicle_arc_part), an
/// omnidirectional one too; location and orientation joints are swept whole. A lifted
/// pair's boxes that split joints below its frame are checked there first
/// (SubdivisionOptions::lifted_frame). Never allocates, never throws.
SubdivisionResult subdivide_pair(const Model& model, Workspace& ws, PairIndex pair, double safety,
                                 const SubdivisionOptions& options, int box_limit, double deadline_us,
                                 double (*clock_us)());

}  // namespace kinsweep
