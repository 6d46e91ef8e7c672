#include "kinsweep/tree/swept_volumes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "kinsweep/core/error.hpp"
#include "kinsweep/geometry/pieces.hpp"
#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/simd/point_kernels.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

namespace {

constexpr std::size_t kPieceUnreduced = 4;  // a lifted piece keeps up to this many times the cap

// Joint kinds a fixed body is lifted through: the mobile-base chain, whose operations
// multiply the points of every body riding on it.
bool liftable_kind(JointKind kind) {
  return kind == JointKind::Location || kind == JointKind::Orientation || kind == JointKind::Vehicle;
}

}  // namespace

// Where each pair is checked. A side whose path to the common frame crosses only fixed
// joints may be lifted through the other side's liftable joints below it.
struct SweptVolumes::CheckPlan {
  struct Lift {
    BodyIndex body;    // the fixed body
    FrameIndex frame;  // the frame it is lifted to
    int level_from = 0;              // level of the common frame in the fixed body's path
    std::vector<JointIndex> joints;  // crossed parent to child
  };
  std::vector<Lift> lifts;
  std::vector<int> pair_lift;                     // per pair: its lift, or -1
  std::vector<int> check_level_a, check_level_b;  // per pair: the levels it is checked at
  std::vector<int> needed;     // per body: the last level sweep() computes
  std::vector<int> on_demand;  // per body: the last level swept on demand (lifted pairs' moving bodies)
};

// The slots of every volume: each body's levels up to the last one needed, then the
// lifted volumes and the pieces. Points multiply along a chain, so a model whose
// volumes could need more than max_total_points is refused here, not in the cycle.
struct SweptVolumes::SlotPlan {
  std::vector<Slot>* slots = nullptr;
  std::size_t max_total_points = 0, cap = 0;
  bool every = false;
  std::string model;
  std::size_t largest = 0, total = 0, largest_lift_input = 0;
  std::vector<int> lift_slot;                      // per lift: its last slot
  std::vector<int> lift_piece_set;                 // per lift: its piece set, or -1
  std::vector<std::pair<int, Ssch>> piece_bases;  // (slot, piece): stored once the pool exists

  std::size_t kept(std::size_t n) const { return cap == 0 ? n : std::min(n, cap); }
  void add(std::size_t capacity, bool swept, const std::string& body, const std::string& frame) {
    largest = std::max(largest, capacity);
    slots->push_back(Slot{total, capacity, 0, 0.0, {}, {}, swept, every});
    total += capacity;
    if (total > max_total_points)
      throw Error("model '" + model + "': swept volumes need more than " + std::to_string(max_total_points) +
                  " points in total (at body '" + body + "', frame '" + frame + "')");
  }
  // The capacity after joint j: the points it writes per input point, after the cap.
  std::size_t grown(std::size_t capacity, const Joint& j, const std::string& body, const std::string& frame) const {
    const auto factor = static_cast<std::size_t>(j.op ? j.op->max_points() : 1);
    if (kept(capacity) > max_total_points / std::max<std::size_t>(factor, 1))
      throw Error("body '" + body + "': its swept volume in frame '" + frame + "' could need more than " +
                  std::to_string(max_total_points) + " points; use cheaper operations (circ1, trans1) or fewer points per body");
    return kept(capacity) * factor;
  }
};

SweptVolumes::SweptVolumes(const Model& model, const WorkspaceOptions& options) {
  const std::size_t cap = options.max_points_per_volume;
  if (cap != 0 && cap < 4) throw Error("max_points_per_volume must be 0 (no cap) or at least 4");
  if (options.lift_max_pieces < 0) throw Error("lift_max_pieces must be >= 0");
  if (options.reduction_hull_queries < 0) throw Error("reduction_hull_queries must be >= 0");
  if (options.subdivision_boxes < 0) throw Error("subdivision_boxes must be >= 0");
  fill_on_demand_ = options.fill_on_demand;
  // The SIMD kernels choose their instruction set now, not in the first cycle.
  (void)simd::target();

  const CheckPlan checks = plan_checks(model, options);
  const SlotPlan slots = plan_slots(model, options, checks);
  pool_.assign(slots.total, Vec3::Zero());
  lift_input_.assign(slots.largest_lift_input, Vec3::Zero());
  reducer_ = PointReducer(cap, slots.largest, reduction_hull_bound, options.reduction_hull_queries);
  plan_pairs(model, checks, slots);
  store_constant_volumes(model, slots);
  plan_schedule(model, checks);

  motions_.assign(model.joints().size(), JointMotion{});
  plan_chain_sweep(options, slots.largest);
}

SweptVolumes::CheckPlan SweptVolumes::plan_checks(const Model& model, const WorkspaceOptions& options) {
  const auto bodies = model.bodies();
  const auto joints = model.joints();
  const auto pairs = model.pairs();
  const bool every = options.volumes == VolumeSet::Every;
  CheckPlan c;
  c.pair_lift.assign(pairs.size(), -1);
  c.check_level_a.assign(pairs.size(), 0);
  c.check_level_b.assign(pairs.size(), 0);
  c.needed.assign(bodies.size(), every ? -1 : 0);
  c.on_demand.assign(bodies.size(), -1);
  for (const BodyIndex b : indices<BodyIndex>(bodies.size()))
    if (every) c.needed[b.index()] = static_cast<int>(model.body_path(b).size()) - 1;
  const auto fixed_below = [&](BodyIndex body, int level) {
    for (int l = 0; l < level; ++l)
      if (model.joint(model.path_joint(body, l)).op) return false;
    return true;
  };
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const BodyPair& bp = pairs[p];
    const int la = model.path_level(bp.a, bp.frame), lb = model.path_level(bp.b, bp.frame);
    pair_level_a_.push_back(la);
    pair_level_b_.push_back(lb);
    c.check_level_a[p] = la;
    c.check_level_b[p] = lb;
    if (options.lift_fixed_bodies) {
      const bool fa = fixed_below(bp.a, la), fb = fixed_below(bp.b, lb);
      if (fa != fb) {
        const BodyIndex fixed = fa ? bp.a : bp.b, moving = fa ? bp.b : bp.a;
        const int lm = fa ? lb : la;
        // Deepest level of the moving side reached through liftable joints only (fixed
        // joints may sit between them).
        int deepest = -1;
        for (int k = lm - 1; k >= 0; --k) {
          const Joint& j = model.joint(model.path_joint(moving, k));
          if (!j.op) continue;
          JointMotion probe;
          if (!liftable_kind(j.kind) || !j.op->invert(probe)) break;
          deepest = k;
        }
        if (deepest >= 0) {
          const FrameIndex frame = model.body_path(moving)[static_cast<std::size_t>(deepest)];
          auto it = std::find_if(c.lifts.begin(), c.lifts.end(),
                                 [&](const CheckPlan::Lift& l) { return l.body == fixed && l.frame == frame; });
          if (it == c.lifts.end()) {
            CheckPlan::Lift l{fixed, frame, fa ? la : lb, {}};
            for (int k = lm - 1; k >= deepest; --k) l.joints.push_back(model.path_joint(moving, k));
            c.lifts.push_back(std::move(l));
            it = c.lifts.end() - 1;
          }
          c.pair_lift[p] = static_cast<int>(it - c.lifts.begin());
          (fa ? c.check_level_b : c.check_level_a)[p] = deepest;
          c.on_demand[moving.index()] = std::max(c.on_demand[moving.index()], lm);
        }
      }
    }
    for (const int side : {0, 1}) {
      const BodyIndex body = side == 0 ? bp.a : bp.b;
      const int level = side == 0 ? c.check_level_a[p] : c.check_level_b[p];
      c.needed[body.index()] = std::max(c.needed[body.index()], level);
    }
  }
  return c;
}

SweptVolumes::SlotPlan SweptVolumes::plan_slots(const Model& model, const WorkspaceOptions& options, const CheckPlan& checks) {
  const auto bodies = model.bodies();
  const auto frames = model.frames();
  const auto joints = model.joints();
  SlotPlan plan;
  plan.slots = &slots_;
  plan.max_total_points = options.max_total_points;
  plan.cap = options.max_points_per_volume;
  plan.every = options.volumes == VolumeSet::Every;
  plan.model = model.name();

  slot_begin_.assign(1, 0);
  for (const BodyIndex b : indices<BodyIndex>(bodies.size())) {
    const auto path = model.body_path(b);
    const Body& body = model.body(b);
    std::size_t capacity = body.shape.points.size();  // level 0 may exceed the cap before reduction
    for (int level = 0; level < static_cast<int>(path.size()); ++level) {
      const bool swept = level <= checks.needed[b.index()];
      const bool allocated = swept || level <= checks.on_demand[b.index()];
      const std::string& frame = model.frame(path[static_cast<std::size_t>(level)]).name;
      if (level > 0 && allocated) capacity = plan.grown(capacity, model.joint(model.path_joint(b, level - 1)), body.name, frame);
      plan.add(allocated ? capacity : 0, swept, body.name, frame);
    }
    slot_begin_.push_back(static_cast<int>(slots_.size()));
  }

  // The slots and steps (into `steps`) that carry a volume of `capacity` points in slot
  // `from` up lift l's joints; returns the last slot. `swept`: by sweep(), else on demand.
  const auto lift_chain = [&](const CheckPlan::Lift& l, int from, std::size_t capacity, bool swept,
                              std::vector<LiftStep>& steps) {
    const std::string& body = model.body(l.body).name;
    for (const JointIndex j : l.joints) {
      const Joint& joint = model.joint(j);
      plan.largest_lift_input = std::max(plan.largest_lift_input, capacity);
      const std::string& frame = model.frame(joint.child_frame).name;
      capacity = plan.grown(capacity, joint, body, frame);
      plan.add(capacity, swept, body, frame);
      const int to = static_cast<int>(slots_.size()) - 1;
      steps.push_back(LiftStep{j, from, to, joint.X_parent_joint.inverse()});
      from = to;
    }
    return from;
  };
  const auto& lifts = checks.lifts;
  plan.lift_slot.assign(lifts.size(), -1);
  for (std::size_t i = 0; i < lifts.size(); ++i) {
    const int from = slot_begin_[lifts[i].body.index()] + lifts[i].level_from;
    plan.lift_slot[i] = lift_chain(lifts[i], from, slots_[static_cast<std::size_t>(from)].capacity, true, lift_steps_);
  }

  // Pieces of large lifted bodies (WorkspaceOptions::lift_piece_extent): each piece a
  // constant volume in the common frame, carried up the lift's joints on demand.
  plan.lift_piece_set.assign(lifts.size(), -1);
  for (std::size_t i = 0; i < lifts.size(); ++i) {
    const CheckPlan::Lift& l = lifts[i];
    const std::string& name = model.body(l.body).name;
    // The body's own shape in the common frame (its fixed joints' transforms in sweep()'s
    // order): the pieces cover the body itself, not its reduced volume.
    Ssch shape = model.body(l.body).shape;
    for (int level = 0; level < l.level_from; ++level) {
      const Isometry& X = model.joint(model.path_joint(l.body, level)).X_parent_joint;
      for (Vec3& p : shape.points) p = X * p;
    }
    std::vector<Ssch> pieces = split_into_pieces(shape.view(), options.lift_piece_extent, options.lift_max_pieces);
    if (pieces.empty()) continue;
    PieceSet set;
    set.first_piece = static_cast<int>(piece_slot_.size());
    set.pieces = static_cast<int>(pieces.size());
    set.first_step = static_cast<int>(piece_steps_.size());
    const std::string& frame = model.frame(model.body_path(l.body)[static_cast<std::size_t>(l.level_from)]).name;
    for (Ssch& piece : pieces) {
      const std::size_t capacity = piece.points.size();
      plan.add(capacity, true, name, frame);
      const int base = static_cast<int>(slots_.size()) - 1;
      plan.piece_bases.emplace_back(base, std::move(piece));
      const int last = lift_chain(l, base, capacity, false, piece_steps_);  // on demand: lifted_pieces()
      slots_[static_cast<std::size_t>(last)].bounded = true;
      // A piece is a few points, lifted only in stopping cycles: up to kPieceUnreduced × the
      // cap, its last volume keeps every point, which costs its distance query less than
      // the reduction would cost, and adds no growth.
      Slot& lifted = slots_[static_cast<std::size_t>(last)];
      lifted.unreduced = plan.cap != 0 && lifted.capacity <= kPieceUnreduced * plan.cap;
      piece_slot_.push_back(last);
    }
    set.steps = static_cast<int>(piece_steps_.size()) - set.first_step;
    plan.lift_piece_set[i] = static_cast<int>(piece_sets_.size());
    piece_sets_.push_back(set);
  }
  piece_views_.assign(piece_slot_.size(), LiftedPiece{});
  return plan;
}

void SweptVolumes::plan_pairs(const Model& model, const CheckPlan& checks, const SlotPlan& slots) {
  const auto pairs = model.pairs();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const BodyPair& bp = pairs[p];
    int sa = slot_begin_[bp.a.index()] + checks.check_level_a[p];
    int sb = slot_begin_[bp.b.index()] + checks.check_level_b[p];
    FrameIndex frame = bp.frame;
    BodyIndex lifted;
    const int lift = checks.pair_lift[p];
    if (lift >= 0) {
      const CheckPlan::Lift& l = checks.lifts[static_cast<std::size_t>(lift)];
      (l.body == bp.a ? sa : sb) = slots.lift_slot[static_cast<std::size_t>(lift)];
      frame = l.frame;
      lifted = l.body;
    }
    pair_common_slot_a_.push_back(lifted.is_valid() ? slot_begin_[bp.a.index()] + pair_level_a_[p] : -1);
    pair_common_slot_b_.push_back(lifted.is_valid() ? slot_begin_[bp.b.index()] + pair_level_b_[p] : -1);
    pair_slot_a_.push_back(sa);
    pair_slot_b_.push_back(sb);
    // Bounding spheres cost a pass over the points: only the broadphase's are kept.
    slots_[static_cast<std::size_t>(sa)].bounded = slots_[static_cast<std::size_t>(sb)].bounded = true;
    pair_frame_.push_back(frame);
    pair_common_frame_.push_back(bp.frame);
    pair_lifted_body_.push_back(lifted);
    pair_piece_set_.push_back(lift >= 0 ? slots.lift_piece_set[static_cast<std::size_t>(lift)] : -1);
  }
}

void SweptVolumes::store_constant_volumes(const Model& model, const SlotPlan& slots) {
  const auto bodies = model.bodies();
  const auto store = [&](Slot& s, const Ssch& shape) {
    std::copy(shape.points.begin(), shape.points.end(), pool_.begin() + static_cast<std::ptrdiff_t>(s.offset));
    double growth = 0.0;
    s.count = slots.cap == 0 ? shape.points.size() : reducer_.reduce(pool_.data() + s.offset, shape.points.size(), &growth);
    s.radius = shape.radius + growth;
  };
  // Level 0 is the static shape: constant, so stored (and reduced) once here.
  for (const BodyIndex b : indices<BodyIndex>(bodies.size())) {
    Slot& s = slots_[static_cast<std::size_t>(slot_begin_[b.index()])];
    store(s, model.body(b).shape);
    s.bounds = bounding_sphere(SschView{std::span<const Vec3>(pool_).subspan(s.offset, s.count), s.radius}, &s.box);
    s.bounded = true;  // constant: computed once here anyway
  }
  for (const auto& [slot, piece] : slots.piece_bases) store(slots_[static_cast<std::size_t>(slot)], piece);  // constant too
}

// A frame at depth k (joints between it and the root) is crossed by its parent joint
// only after every joint below it, so groups are sorted by depth, deepest first.
void SweptVolumes::plan_schedule(const Model& model, const CheckPlan& checks) {
  const auto bodies = model.bodies();
  const auto joints = model.joints();
  std::vector<std::vector<Step>> by_joint(joints.size());
  std::vector<int> depth(joints.size(), 0);
  for (const BodyIndex b : indices<BodyIndex>(bodies.size())) {
    const int levels = static_cast<int>(model.body_path(b).size());
    for (int level = 1; level < levels && level <= checks.needed[b.index()]; ++level) {
      const JointIndex j = model.path_joint(b, level - 1);
      by_joint[j.index()].push_back(Step{b, level});
      depth[j.index()] = levels - level;
    }
  }
  std::vector<JointIndex> joint_order;
  for (const JointIndex j : indices<JointIndex>(joints.size()))
    if (!by_joint[j.index()].empty()) joint_order.push_back(j);
  std::stable_sort(joint_order.begin(), joint_order.end(), [&](JointIndex x, JointIndex y) { return depth[x.index()] > depth[y.index()]; });
  std::size_t largest_group = 0;
  for (const JointIndex j : joint_order) {
    const auto& steps = by_joint[j.index()];
    groups_.push_back(JointGroup{j, static_cast<int>(steps_.size()), static_cast<int>(steps_.size() + steps.size())});
    steps_.insert(steps_.end(), steps.begin(), steps.end());
    largest_group = std::max(largest_group, steps.size());
  }
  tasks_.assign(largest_group, SweepTask{});
  variant_tasks_.assign(largest_group, SweepTask{});
  task_steps_.assign(largest_group, 0);
  variant_steps_.assign(largest_group, 0);
}

// Subdivision (monitor/subdivision_scratch.hpp) needs the point cap: without it a
// sub-box's sweep has no bounded cost, and its buffers would be as large as the largest
// uncapped volume.
void SweptVolumes::plan_chain_sweep(const WorkspaceOptions& options, std::size_t largest) {
  const std::size_t cap = options.max_points_per_volume;
  if (options.subdivision_boxes == 0 || cap == 0) return;
  chain_ = ChainSweep(largest, cap, options.reduction_hull_queries, options.fill_on_demand);
}

int SweptVolumes::pair_pieces(PairIndex pair) const {
  const int set = pair_piece_set_[static_cast<std::size_t>(pair)];
  return set < 0 ? 0 : piece_sets_[static_cast<std::size_t>(set)].pieces;
}

SschView SweptVolumes::shape_volume(BodyIndex body) const { return slot_view(slot_begin_[body.index()]); }

SschView SweptVolumes::slot_view(int slot) const {
  const Slot& s = slots_[static_cast<std::size_t>(slot)];
  return SschView{std::span<const Vec3>(pool_).subspan(s.offset, s.count), s.radius};
}

bool SweptVolumes::has_volume(BodyIndex body, int level) const {
  return slots_[static_cast<std::size_t>(slot_begin_[body.index()] + level)].swept;
}

SschView SweptVolumes::volume(BodyIndex body, int level) const {
  if (!has_volume(body, level))
    throw Error("volume of body " + std::to_string(body) + " at level " + std::to_string(level) +
                " is not swept: the workspace computes the checked volumes only (WorkspaceOptions::volumes)");
  return slot_view(slot_begin_[body.index()] + level);
}

const BoundingSphere& SweptVolumes::bounds(BodyIndex body, int level) const {
  const Slot& s = slots_[static_cast<std::size_t>(slot_begin_[body.index()] + level)];
  if (!s.swept || !s.bounded)
    throw Error("bounds of body " + std::to_string(body) + " at level " + std::to_string(level) +
                " are not kept: only those of the checked volumes are (WorkspaceOptions::volumes)");
  return s.bounds;
}

BoundingSphere bounding_sphere(SschView v, BoundingBox* box) {
  Vec3 lo, hi;
  simd::box(v.points.data(), v.points.size(), lo, hi);
  if (box) {
    // The radius added in floating point could round inwards: pad by a relative margin.
    const double pad = v.radius + 1e-12 * (std::max(lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()) + v.radius);
    box->lo = lo.array() - pad;
    box->hi = hi.array() + pad;
  }
  BoundingSphere s;
  s.center = 0.5 * (lo + hi);
  const double r2 = simd::max_squared_distance(v.points.data(), v.points.size(), s.center);
  // Rounding of the centre and the norm: a relative margin keeps the sphere containing.
  s.radius = std::sqrt(r2) * (1.0 + 1e-12) + v.radius;
  return s;
}

double bounding_sphere_flops(std::size_t points, bool box) {
  // Box pad 3 and corners 6; centre 6; per point p − centre and its squared norm, 8; the
  // radius with its margin, 3.
  return (box ? 9.0 : 0.0) + 6.0 + 8.0 * static_cast<double>(points) + 3.0;
}

int SweptVolumes::levels(BodyIndex body) const { return slot_begin_[body.index() + 1] - slot_begin_[body.index()]; }

}  // namespace kinsweep
