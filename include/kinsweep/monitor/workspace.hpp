// The preallocated, mutable workspace of one monitor: the swept volumes (tree layer), and
// the monitor's per-cycle data: the pair results, their warm starts, the distance step's
// order and the subdivision's boxes.
// Created once per model (set-up); the cycle never allocates.
#pragma once

#include <span>
#include <vector>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/monitor/subdivision_scratch.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/tree/swept_volumes.hpp"

namespace kinsweep {

/// Result of one checked pair, in distance_frame().
struct PairResult {
  DistanceResult distance;
  DistanceCache cache;  ///< warm start kept across cycles (last separating direction)
  /// A lifted pair (WorkspaceOptions::lift_fixed_bodies) whose lifted distance would stop
  /// the robot is checked again in its common frame, and keeps the larger bound: then
  /// true, and `distance` and its witnesses are in the common frame (so too after a
  /// subdivision, unless its nearest box was certified in pair_frame(), see
  /// SubdivisionOptions::lifted_frame).
  bool in_common_frame = false;
  DistanceCache common_cache;  ///< warm start of that check
  /// Sub-boxes this cycle's subdivision swept for the pair (0: not subdivided) and their
  /// deepest halving; `distance` is then the subdivision's, in distance_frame().
  int subdivision_boxes = 0;
  int subdivision_depth = 0;
  /// Pieces the lifted body was checked as this cycle (WorkspaceOptions::lift_piece_extent;
  /// 0: none). `distance` is then the least over the pieces, in pair_frame().
  int lifted_pieces = 0;
};

/// What run_cycle() reads and writes: the volumes it sweeps, and one PairResult per
/// Model::pairs() entry that the next cycle warm-starts from.
class Workspace : public SweptVolumes {
 public:
  /// Sizes every buffer for the worst case of `model`. Throws Error as SweptVolumes.
  explicit Workspace(const Model& model, const WorkspaceOptions& options = {})
      : SweptVolumes(model, options),
        pairs_(model.pairs().size()),
        pair_order_(model.pairs().size(), PairIndex(0)),
        pair_lower_(model.pairs().size(), 0.0),
        subdivision_(model, *this, options) {}

  std::span<PairResult> pairs() { return pairs_; }
  std::span<const PairResult> pairs() const { return pairs_; }
  /// The frame of the pair's last distance and witness points: pair_frame(pair), or the
  /// common frame where PairResult::in_common_frame.
  FrameIndex distance_frame(PairIndex pair) const {
    return pairs_[pair].in_common_frame ? pair_common_frame(pair) : pair_frame(pair);
  }

  /// Scratch for the distance step: pair order and lower bounds (size = pairs).
  std::span<PairIndex> pair_order() { return pair_order_; }
  std::span<double> pair_lower_bounds() { return pair_lower_; }
  /// The boxes of the subdivision of a pair (CycleOptions::subdivision).
  SubdivisionScratch& subdivision() { return subdivision_; }

 private:
  std::vector<PairResult> pairs_;
  std::vector<PairIndex> pair_order_;
  std::vector<double> pair_lower_;
  SubdivisionScratch subdivision_;
};

}  // namespace kinsweep
