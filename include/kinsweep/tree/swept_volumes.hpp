// The preallocated swept volumes of one monitor: every body's volume in every frame the
// pair table reads, the volumes each pair is checked with, and their lifts and scratch.
// Created once per model (set-up); the sweep never allocates. The per-cycle pair results
// are the monitor's (monitor/workspace.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "kinsweep/core/flop_count.hpp"
#include "kinsweep/core/index.hpp"
#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/joints/joint_motion.hpp"
#include "kinsweep/joints/joint_operation.hpp"
#include "kinsweep/tree/chain_sweep.hpp"
#include "kinsweep/tree/sweep_flops.hpp"

namespace kinsweep {

class Model;

/// A sphere containing a whole swept volume (broadphase).
struct BoundingSphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

/// An axis-aligned box containing a whole swept volume (broadphase): tighter than the
/// sphere for long, thin volumes such as walls and tables.
struct BoundingBox {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
};

/// Which volumes sweep() computes.
enum class VolumeSet {
  /// Those the pair table reads, and those they are built from: the cycle's default.
  Checked,
  /// Every body in every frame of its path down to the root (drawing, export).
  Every,
};

struct WorkspaceOptions {
  /// Most points a swept volume keeps. Larger sets are reduced conservatively
  /// (reduce_points: extreme points kept, radius grown to cover the rest). 0: no cap.
  std::size_t max_points_per_volume = 64;
  /// Exact point-to-hull queries (GJK) per reduction, for the dropped points whose cheap
  /// bound (the triangle of their three nearest kept points) would grow the radius most:
  /// the radius then grows by at most their true distance to the kept hull, which can be
  /// many times less (docs/point-reduction.md). Bounds a reduction's extra cost. 0: none.
  int reduction_hull_queries = 0;
  /// Volumes swept on demand in stopping cycles (subdivision sub-boxes, the common-frame
  /// re-check of lifted pairs) fill the point cap's free slots in their last reduction,
  /// where that tightens them (PointReducer::reduce, docs/point-reduction.md), as lifted
  /// volumes always do. The cycle's own sweep does not: a filled volume costs every joint
  /// after it. false: the on-demand volumes are bit-identical to the sweep's.
  bool fill_on_demand = true;
  /// Refuse models whose worst case needs more points than this in total.
  std::size_t max_total_points = 20'000'000;
  VolumeSet volumes = VolumeSet::Checked;
  /// A pair of a body fixed in the pair's common frame (the environment) and a body
  /// behind location, orientation or vehicle joints is checked in the frame below
  /// those joints: the fixed body is swept up through their inverse motions
  /// (JointOperation::invert) instead of the moving body down. The exact sets are the
  /// same; the points are far fewer where many bodies ride on one mobile base.
  /// docs/realtime.md#lifted-pairs.
  bool lift_fixed_bodies = true;
  /// A lifted body longer than this [m] along any axis is also split into pieces no
  /// longer (geometry/pieces.hpp), each lifted on its own. A lifted volume takes the
  /// radius of the body's farthest point from the moving joints; a piece's, of its own.
  /// A lifted pair the whole lifted body and its common frame both leave at or below
  /// the safety distance is checked against the pieces (docs/realtime.md#lifted-pieces).
  /// 0: no pieces.
  double lift_piece_extent = 0.5;
  /// Most pieces per lifted body (the edge grows until they fit): bounds the check's cost.
  int lift_max_pieces = 16;
  /// Most sub-boxes one stopping pair may be split into by CycleOptions::subdivision
  /// (docs/subdivision.md): sizes its buffers. 0, or no point cap
  /// (max_points_per_volume = 0): none, and no subdivision.
  int subdivision_boxes = 256;
};

class SweptVolumes {
 public:
  /// Sizes every buffer for the worst case of `model`. Throws Error when the worst
  /// case exceeds options.max_total_points (points multiply along chains).
  explicit SweptVolumes(const Model& model, const WorkspaceOptions& options = {});

  /// Volume V^k of body `body` at `level` of its path (0: own frame, last: root),
  /// valid after sweep(). Throws Error unless has_volume(body, level).
  SschView volume(BodyIndex body, int level) const;
  /// A sphere containing volume(body, level), valid after sweep(). Throws as volume(),
  /// and under VolumeSet::Checked for volumes no pair is checked with.
  const BoundingSphere& bounds(BodyIndex body, int level) const;
  int levels(BodyIndex body) const;
  /// Most points volume(body, level) can hold: scratch for copies of it is sized by this.
  std::size_t volume_capacity(BodyIndex body, int level) const { return slots_[static_cast<std::size_t>(slot_begin_[body.index()] + level)].capacity; }
  /// Whether sweep() computes volume(body, level): always under VolumeSet::Every.
  bool has_volume(BodyIndex body, int level) const;

  /// The volumes pair `pair` is checked with, both in frame pair_frame(pair): the pair's
  /// common frame, or for a lifted pair (WorkspaceOptions::lift_fixed_bodies) the frame
  /// below the lifted joints.
  SschView pair_volume_a(PairIndex pair) const { return slot_view(pair_slot_a_[pair]); }
  SschView pair_volume_b(PairIndex pair) const { return slot_view(pair_slot_b_[pair]); }
  const BoundingSphere& pair_bounds_a(PairIndex pair) const { return slots_[pair_slot_a_[pair]].bounds; }
  const BoundingSphere& pair_bounds_b(PairIndex pair) const { return slots_[pair_slot_b_[pair]].bounds; }
  const BoundingBox& pair_box_a(PairIndex pair) const { return slots_[pair_slot_a_[pair]].box; }
  const BoundingBox& pair_box_b(PairIndex pair) const { return slots_[pair_slot_b_[pair]].box; }
  FrameIndex pair_frame(PairIndex pair) const { return pair_frame_[pair]; }
  /// The pair's common frame (BodyPair::frame): pair_frame(pair) unless the pair is lifted.
  FrameIndex pair_common_frame(PairIndex pair) const { return pair_common_frame_[pair]; }
  /// The body lifted into pair_frame(pair) (fixed in the common frame), or invalid (-1)
  /// when the pair is checked in its common frame.
  BodyIndex pair_lifted_body(PairIndex pair) const { return pair_lifted_body_[pair]; }
  bool pair_lifted(PairIndex pair) const { return pair_lifted_body_[pair].is_valid(); }

  std::span<JointMotion> motions() { return motions_; }
  std::span<const JointMotion> motions() const { return motions_; }
  /// Call after writing motions(): the volumes computed on demand (lifted pieces,
  /// common-frame volumes) are computed anew from them at their next use, as after
  /// sweep(). Without it a caller that changes the motions but does not sweep would get
  /// those of the old motions, which need not cover the new ones.
  void motions_changed() { ++epoch_; }
  /// Level of the pair's common frame (BodyPair::frame) in the path of body a / b.
  int pair_level_a(PairIndex pair) const { return pair_level_a_[pair]; }
  int pair_level_b(PairIndex pair) const { return pair_level_b_[pair]; }

  std::size_t point_capacity() const { return pool_.size(); }
  /// WorkspaceOptions::max_points_per_volume (0: no cap).
  std::size_t point_cap() const { return reducer_.cap(); }

  /// Level 0 of a body: its shape, reduced to the cap once at set-up.
  SschView shape_volume(BodyIndex body) const;
  /// Single-body sweeps under other motions (a subdivided pair's boxes, monitor/subdivision.hpp).
  ChainSweep& chain_sweep() { return chain_; }

  /// Lifted volumes: a fixed body's volume carried from a pair's common frame up
  /// through joints (parent to child), step by step, after the downward sweep.
  struct LiftStep {
    JointIndex joint;
    int from = 0, to = 0;     ///< volume slots (lifted_volume())
    Isometry X_joint_parent;  ///< inverse of the joint's fixed transform
  };
  std::span<const LiftStep> lift_steps() const { return lift_steps_; }
  /// The volume in a LiftStep slot, valid after sweep().
  SschView lifted_volume(int slot) const { return slot_view(slot); }

  /// One piece of a lifted body (WorkspaceOptions::lift_piece_extent) in pair_frame().
  struct LiftedPiece {
    SschView volume;
    BoundingSphere bounds;
    BoundingBox box;
  };
  /// How many pieces pair `pair`'s lifted body is split into (0: not split, or not lifted).
  int pair_pieces(PairIndex pair) const;

  /// While `counter` is set, sweep() and the on-demand sweeps add the flops of the calls
  /// they make to it (tree/sweep_flops.hpp; for `kinsweep bench`, not the cycle: the
  /// counts may allocate). Null (the default) stops counting.
  void count_flops(SweepFlops* counter) { flops_ = counter; }

 private:
  friend void sweep(const Model&, SweptVolumes&);
  friend std::pair<SschView, SschView> common_frame_volumes(const Model&, SweptVolumes&, PairIndex);
  friend std::span<const LiftedPiece> lifted_pieces(const Model&, SweptVolumes&, PairIndex);
  struct Slot {
    std::size_t offset = 0;
    std::size_t capacity = 0;
    std::size_t count = 0;
    double radius = 0.0;
    BoundingSphere bounds;
    BoundingBox box;
    bool swept = false;  // computed by sweep() (or constant, level 0)
    bool bounded = false;  // its bounding sphere is kept (the pair table reads it)
    bool unreduced = false;  // keeps every point written (its capacity holds them)
    int epoch = -1;        // on-demand volumes (swept == false): the cycle that computed it
  };
  SschView slot_view(int slot) const;

  // Set-up, in named passes (swept_volumes.cpp): where each pair is checked and which fixed
  // bodies are lifted to meet it; the slots every volume needs; each pair's slots; the
  // constant volumes; the sweep's schedule; the chain sweep of on-demand volumes.
  struct CheckPlan;
  struct SlotPlan;
  CheckPlan plan_checks(const Model& model, const WorkspaceOptions& options);
  SlotPlan plan_slots(const Model& model, const WorkspaceOptions& options, const CheckPlan& checks);
  void plan_pairs(const Model& model, const CheckPlan& checks, const SlotPlan& slots);
  void store_constant_volumes(const Model& model, const SlotPlan& slots);
  void plan_schedule(const Model& model, const CheckPlan& checks);
  void plan_chain_sweep(const WorkspaceOptions& options, std::size_t largest);

  // The `count` points just written into `to` from `from`: reduced to the cap (`fill`:
  // PointReducer's), the radius grown by the operation's `extra` and the reduction,
  // bounds kept if needed.
  void finish_slot(const Slot& from, Slot& to, std::size_t count, double extra, bool fill = false);
  // What the sweep applies to `count` points: over the cap, the operation's one-point
  // variant (Circ1 for Circ2), which costs less tightness than dropping points after.
  const JointOperation& swept_operation(const JointOperation& op, std::size_t count) const;
  // One step of a lift: the volume in s.from carried through the joint's inverse motion.
  void lift(const Model& model, const LiftStep& s);
  // With count_flops() set: `points` points mapped by a fixed transform.
  void count_transforms(std::size_t points) {
    if (flops_) [[unlikely]] flops_->transforms += flop_cost::kTransform * static_cast<double>(points);
  }
  // With count_flops() set: the volume just finished, and op.flops() of one call on `in`.
  void count_slot(const Slot& to, std::size_t count, double reduction_before);
  void count_operation(const JointOperation& op, const JointMotion& motion, const Isometry* X_parent_joint,
                       std::span<const Vec3> in);
  SweepFlops* flops_ = nullptr;
  std::vector<Vec3> pool_;
  std::vector<Slot> slots_;
  std::vector<int> slot_begin_;  // body -> first slot, size bodies+1
  PointReducer reducer_{0, 0};  // cap 0: no cap
  std::vector<JointMotion> motions_;
  std::vector<int> pair_level_a_, pair_level_b_;
  std::vector<int> pair_slot_a_, pair_slot_b_;  // the volumes each pair is checked with
  std::vector<FrameIndex> pair_frame_, pair_common_frame_;
  std::vector<BodyIndex> pair_lifted_body_;
  std::vector<int> pair_common_slot_a_, pair_common_slot_b_;  // lifted pairs: the common-frame volumes
  int epoch_ = 0;  // sweep() count: the on-demand volumes of this cycle carry it
  bool fill_on_demand_ = true;

  // Sweep schedule: one step per (body, level >= 1), grouped by the joint it crosses,
  // deepest joints first, so every step's input is ready and each joint's motion is
  // planned once per cycle (JointOperation::apply_batch) rather than once per body.
  struct Step {
    BodyIndex body;
    int level = 0;  // destination level
  };
  struct JointGroup {
    JointIndex joint;
    int begin = 0, end = 0;  // into steps_
  };
  std::vector<Step> steps_;
  std::vector<JointGroup> groups_;
  std::vector<SweepTask> tasks_, variant_tasks_;  // capacity: the largest group
  std::vector<int> task_steps_, variant_steps_;

  std::vector<LiftStep> lift_steps_;
  std::vector<Vec3> lift_input_;  // a lifted volume's points in the joint frame

  // Pieces of lifted bodies, lifted on demand: per (body, frame) lift that is split, its
  // pieces' steps (each piece's chain in turn) and views.
  struct PieceSet {
    int first_piece = 0, pieces = 0;
    int first_step = 0, steps = 0;
    int epoch = -1;  // the cycle that lifted them
  };
  std::vector<PieceSet> piece_sets_;
  std::vector<int> pair_piece_set_;  // per pair, -1: none
  std::vector<LiftStep> piece_steps_;
  std::vector<int> piece_slot_;  // per piece: its volume in the lift's frame
  std::vector<LiftedPiece> piece_views_;

  ChainSweep chain_;
};

/// The sphere around an SSCH: centre of the points' bounding box, radius reaching
/// the farthest point plus the SSCH radius. With `box`, also the SSCH's axis-aligned
/// box (the same pass), padded for rounding.
BoundingSphere bounding_sphere(SschView v, BoundingBox* box = nullptr);
/// The flops of bounding_sphere() on `points` points, with or without the box.
double bounding_sphere_flops(std::size_t points, bool box);

/// Step 2 of Sec. III-B: every body's swept volume in every frame down to the root,
/// composing joint operations by eq. (7), from ws.motions(). Never allocates.
void sweep(const Model& model, SweptVolumes& ws);

/// A lifted pair's two volumes in its common frame, valid after sweep(): the moving
/// body's are swept on demand up to that frame (preallocated; at most once per cycle).
/// Never allocates.
std::pair<SschView, SschView> common_frame_volumes(const Model& model, SweptVolumes& ws, PairIndex pair);

/// Pair `pair`'s lifted body as pieces in pair_frame(pair), lifted on demand (at most once
/// per cycle for every pair sharing the lift), valid after sweep() until the next; empty
/// when the body is not split. Their union contains every inverse motion of the body, as
/// the whole lifted volume does. Never allocates.
std::span<const SweptVolumes::LiftedPiece> lifted_pieces(const Model& model, SweptVolumes& ws, PairIndex pair);

}  // namespace kinsweep
