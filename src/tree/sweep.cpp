#include <algorithm>
#include <optional>

#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/tree/chain_sweep.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/tree/swept_volumes.hpp"

namespace kinsweep {

void SweptVolumes::finish_slot(const Slot& from, Slot& to, std::size_t count, double extra, bool fill) {
  Vec3* dst = pool_.data() + to.offset;
  double growth = 0.0;
  const double reduction_before = flops_ ? reducer_.work().flops() : 0.0;
  to.count = to.unreduced && count <= to.capacity ? count : reducer_.reduce(dst, count, &growth, fill);
  to.radius = from.radius + extra + growth;
  if (to.bounded) to.bounds = bounding_sphere(SschView{std::span<const Vec3>(dst, to.count), to.radius}, &to.box);
  if (flops_) [[unlikely]] count_slot(to, count, reduction_before);
}

void SweptVolumes::count_slot(const Slot& to, std::size_t count, double reduction_before) {
  ++flops_->volumes;
  flops_->points_out += count;
  flops_->radii += 2;
  if (to.count != count) ++flops_->reduced_volumes;
  flops_->reductions += reducer_.work().flops() - reduction_before;
  if (to.bounded) flops_->bounds += bounding_sphere_flops(to.count, true);
}

void SweptVolumes::count_operation(const JointOperation& op, const JointMotion& motion, const Isometry* X_parent_joint,
                                std::span<const Vec3> in) {
  flops_->operation_inputs += in.size();
  const std::optional<double> f = op.flops(motion, X_parent_joint, in);
  if (f) {
    flops_->operations += *f;
  } else if (flops_->known) {
    flops_->known = false;
    flops_->unknown_operation = op.name();
  }
}

const JointOperation& SweptVolumes::swept_operation(const JointOperation& op, std::size_t count) const {
  return kinsweep::swept_operation(op, count, reducer_.cap());
}

// Eq. (7): V(r + max_k r_k; [T_{j<-i*} p_k^l]) contains T_{j<-i} V(r; [p_k]), applied
// joint by joint from the body's frame to the root (eq. (8)).
void sweep(const Model& model, SweptVolumes& ws) {
  const auto joints = model.joints();
  SweptVolumes::Slot* slots = ws.slots_.data();
  Vec3* pool = ws.pool_.data();
  const auto from_slot = [&](const SweptVolumes::Step& s) -> SweptVolumes::Slot& {
    return slots[static_cast<std::size_t>(ws.slot_begin_[s.body.index()] + s.level - 1)];
  };
  ++ws.epoch_;  // on-demand volumes of the last cycle are stale now
  // Level 0 (the static shape) was stored by the SweptVolumes constructor; groups run
  // deepest joint first (see SweptVolumes), so each step's input level is ready.
  for (const SweptVolumes::JointGroup& g : ws.groups_) {
    const Joint& joint = model.joint(g.joint);
    const Isometry& X = joint.X_parent_joint;
    const auto finish = [&](const SweptVolumes::Step& s, std::size_t count, double extra) {
      SweptVolumes::Slot& from = from_slot(s);
      ws.finish_slot(from, (&from)[1], count, extra);
    };
    if (!joint.op) {
      for (int i = g.begin; i < g.end; ++i) {
        const SweptVolumes::Step& s = ws.steps_[static_cast<std::size_t>(i)];
        const SweptVolumes::Slot& from = from_slot(s);
        const Vec3* in = pool + from.offset;
        Vec3* dst = pool + (&from)[1].offset;
        for (std::size_t k = 0; k < from.count; ++k) dst[k] = X * in[k];
        ws.count_transforms(from.count);
        finish(s, from.count, 0.0);
      }
      continue;
    }
    const JointOperation* op = joint.op.get();
    const JointOperation* one = op->one_point_variant();
    std::size_t n_op = 0, n_one = 0;
    for (int i = g.begin; i < g.end; ++i) {
      const SweptVolumes::Step& s = ws.steps_[static_cast<std::size_t>(i)];
      const SweptVolumes::Slot& from = from_slot(s);
      const SweepTask t{std::span<const Vec3>(pool + from.offset, from.count), pool + (&from)[1].offset, {}};
      if (&ws.swept_operation(*op, from.count) != op) {
        ws.variant_tasks_[n_one] = t;
        ws.variant_steps_[n_one++] = i;
      } else {
        ws.tasks_[n_op] = t;
        ws.task_steps_[n_op++] = i;
      }
    }
    const JointMotion& motion = ws.motions_[g.joint.index()];
    const auto run = [&](const JointOperation& o, std::vector<SweepTask>& tasks, const std::vector<int>& steps, std::size_t n) {
      if (n == 0) return;
      o.sweep_batch(motion, &X, std::span<SweepTask>(tasks.data(), n));
      if (ws.flops_) [[unlikely]]
        for (std::size_t k = 0; k < n; ++k) ws.count_operation(o, motion, &X, tasks[k].in);
      for (std::size_t k = 0; k < n; ++k) {
        const SweepTask& t = tasks[k];
        finish(ws.steps_[static_cast<std::size_t>(steps[k])], static_cast<std::size_t>(t.result.count), t.result.radius);
      }
    };
    run(*op, ws.tasks_, ws.task_steps_, n_op);
    if (one) run(*one, ws.variant_tasks_, ws.variant_steps_, n_one);
    if (ws.flops_) ws.flops_->one_point_substitutions += n_one;
  }

  for (const SweptVolumes::LiftStep& s : ws.lift_steps_) ws.lift(model, s);
}

// Lifted volumes (WorkspaceOptions::lift_fixed_bodies): X(q)^-1 = M(q)^-1·X_joint_parent
// for a joint X(q) = X_parent_joint·M(q), so a point of the parent frame is taken into
// the joint frame and swept by the operation under the inverse motion set.
void SweptVolumes::lift(const Model& model, const LiftStep& s) {
  const Joint& joint = model.joint(s.joint);
  const Slot& from = slots_[static_cast<std::size_t>(s.from)];
  Slot& to = slots_[static_cast<std::size_t>(s.to)];
  const Vec3* src = pool_.data() + from.offset;
  Vec3* dst = pool_.data() + to.offset;
  PointSweep r{static_cast<int>(from.count), 0.0};
  if (joint.op) {
    Vec3* in = lift_input_.data();
    for (std::size_t k = 0; k < from.count; ++k) in[k] = s.X_joint_parent * src[k];
    JointMotion inverse = motions_[s.joint.index()];
    joint.op->invert(inverse);  // true: checked when the lift was planned
    r = joint.op->apply_all(inverse, std::span<const Vec3>(in, from.count), dst);
    if (flops_) [[unlikely]] count_operation(*joint.op, inverse, nullptr, std::span<const Vec3>(in, from.count));
  } else {
    for (std::size_t k = 0; k < from.count; ++k) dst[k] = s.X_joint_parent * src[k];
  }
  count_transforms(from.count);
  // A lifted volume is a few clusters (each point's arc through the vehicle's inverse
  // motion) far apart: the reduction fills the cap, which tightens it many times.
  finish_slot(from, to, static_cast<std::size_t>(r.count), r.radius, true);
}

std::span<const SweptVolumes::LiftedPiece> lifted_pieces(const Model& model, SweptVolumes& ws, PairIndex pair) {
  const int index = ws.pair_piece_set_[static_cast<std::size_t>(pair)];
  if (index < 0) return {};
  SweptVolumes::PieceSet& set = ws.piece_sets_[static_cast<std::size_t>(index)];
  if (set.epoch != ws.epoch_) {
    for (int k = 0; k < set.steps; ++k) ws.lift(model, ws.piece_steps_[static_cast<std::size_t>(set.first_step + k)]);
    for (int k = 0; k < set.pieces; ++k) {
      const int slot = ws.piece_slot_[static_cast<std::size_t>(set.first_piece + k)];
      const SweptVolumes::Slot& s = ws.slots_[static_cast<std::size_t>(slot)];
      ws.piece_views_[static_cast<std::size_t>(set.first_piece + k)] = {ws.slot_view(slot), s.bounds, s.box};
    }
    set.epoch = ws.epoch_;
  }
  return std::span<const SweptVolumes::LiftedPiece>(ws.piece_views_)
      .subspan(static_cast<std::size_t>(set.first_piece), static_cast<std::size_t>(set.pieces));
}

std::pair<SschView, SschView> common_frame_volumes(const Model& model, SweptVolumes& ws, PairIndex pair) {
  const BodyPair& bp = model.pairs()[static_cast<std::size_t>(pair)];
  const BodyIndex moving = ws.pair_lifted_body_[static_cast<std::size_t>(pair)] == bp.a ? bp.b : bp.a;
  const int target = moving == bp.a ? ws.pair_common_slot_a_[static_cast<std::size_t>(pair)]
                                    : ws.pair_common_slot_b_[static_cast<std::size_t>(pair)];
  const int first = ws.slot_begin_[moving.index()];
  const auto ready = [&](int slot) {
    const SweptVolumes::Slot& s = ws.slots_[static_cast<std::size_t>(slot)];
    return s.swept || s.epoch == ws.epoch_;
  };
  // From the last volume this cycle has, up to the common frame, as sweep() would.
  int slot = target;
  while (!ready(slot)) --slot;
  for (; slot < target; ++slot) {
    SweptVolumes::Slot& from = ws.slots_[static_cast<std::size_t>(slot)];
    SweptVolumes::Slot& to = ws.slots_[static_cast<std::size_t>(slot + 1)];
    const JointIndex j = model.path_joint(moving, slot - first);
    const Joint& joint = model.joint(j);
    const Vec3* in = ws.pool_.data() + from.offset;
    Vec3* dst = ws.pool_.data() + to.offset;
    PointSweep r{static_cast<int>(from.count), 0.0};
    if (joint.op) {
      SweepTask task{std::span<const Vec3>(in, from.count), dst, {}};
      const JointOperation& op = ws.swept_operation(*joint.op, from.count);
      const JointMotion& motion = ws.motions_[j.index()];
      op.sweep_batch(motion, &joint.X_parent_joint, std::span<SweepTask>(&task, 1));
      if (ws.flops_) [[unlikely]] ws.count_operation(op, motion, &joint.X_parent_joint, task.in);
      r = task.result;
    } else {
      for (std::size_t k = 0; k < from.count; ++k) dst[k] = joint.X_parent_joint * in[k];
      ws.count_transforms(from.count);
    }
    // Filled at the common frame only: a filled volume would cost every joint after it.
    ws.finish_slot(from, to, static_cast<std::size_t>(r.count), r.radius, ws.fill_on_demand_ && slot + 1 == target);
    to.epoch = ws.epoch_;
  }
  return {ws.slot_view(ws.pair_common_slot_a_[static_cast<std::size_t>(pair)]),
          ws.slot_view(ws.pair_common_slot_b_[static_cast<std::size_t>(pair)])};
}

}  // namespace kinsweep
