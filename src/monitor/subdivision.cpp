#include "kinsweep/monitor/subdivision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "kinsweep/joints/vehicle.hpp"
#include "pair_bounds.hpp"

namespace kinsweep {
namespace {

double steady_now_us() {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Open boxes as a min-heap by bound (std heap algorithms on the preallocated array; ties
// by box index: deterministic).
struct OpenBoxes {
  int* data;
  int size = 0;
  const double* bound;
  // std's heaps keep the largest first: "after" orders the nearest box first.
  bool after(int x, int y) const { return bound[x] > bound[y] || (bound[x] == bound[y] && x > y); }
  void push(int box) {
    data[size++] = box;
    std::push_heap(data, data + size, [this](int x, int y) { return after(x, y); });
  }
  void pop() { std::pop_heap(data, data + size--, [this](int x, int y) { return after(x, y); }); }
};

// The interval a box splits of a joint of kind `kind` (null: none): a revolute or
// prismatic joint's coordinate; a vehicle's part of its braking arcs (vehicle_arc_part()).
// Q_circ (eq. (21)) is the union over the arcs' parts, and every vehicle operation covers
// Q_circ of the box it is given, so the halves cover the motions as a coordinate's halves
// do (docs/subdivision.md#vehicles).
Interval JointMotion::*split_field(JointKind kind) {
  switch (kind) {
    case JointKind::Revolute:
    case JointKind::Prismatic: return &JointMotion::q;
    case JointKind::Vehicle: return &JointMotion::fraction;
    default: return nullptr;
  }
}

}  // namespace

SubdivisionResult subdivide_pair(const Model& model, Workspace& ws, PairIndex pair, double safety,
                                 const SubdivisionOptions& options, int box_limit, double deadline_us,
                                 double (*clock_us)()) {
  SubdivisionResult out;
  SubdivisionScratch& d = ws.subdivision();
  box_limit = std::min({box_limit, options.max_boxes, d.max_boxes});
  if (box_limit < 1) return out;
  const BodyPair& bp = model.pairs()[static_cast<std::size_t>(pair)];
  const int la = ws.pair_level_a(pair), lb = ws.pair_level_b(pair);
  const auto motions = ws.motions();

  // The candidates: the moving 1-DOF joints and the vehicles of the two chains (disjoint
  // below the lowest common frame). Their motions are copied; a box sets one interval of each.
  int n = 0;
  for (int side = 0; side < 2; ++side) {
    const BodyIndex body = side == 0 ? bp.a : bp.b;
    for (int l = 0; l < (side == 0 ? la : lb); ++l) {
      const JointIndex j = model.path_joint(body, l);
      d.motions[j.index()] = motions[j.index()];
      Interval JointMotion::*field = split_field(model.joint(j).kind);
      if (field && model.joint(j).op && d.joint_slot[j.index()] < 0) {
        d.joint_slot[j.index()] = n;
        d.fields[static_cast<std::size_t>(n)] = field;
        d.side[static_cast<std::size_t>(n)] = side;
        d.level[static_cast<std::size_t>(n)] = l;
        d.joints[static_cast<std::size_t>(n++)] = j;
      }
    }
  }
  // A lifted pair (SubdivisionOptions::lifted_frame): the moving side, the level of the
  // pair's frame in its path, and the lifted obstacle there (swept by sweep()).
  int lift_side = -1, lift_level = 0;
  SschView lifted_obstacle;
  if (options.lifted_frame && ws.pair_lifted(pair)) {
    lift_side = ws.pair_lifted_body(pair) == bp.a ? 1 : 0;
    const int end = lift_side == 0 ? la : lb;
    lift_level = std::min(model.path_level(lift_side == 0 ? bp.a : bp.b, ws.pair_frame(pair)), end);
    lifted_obstacle = lift_side == 0 ? ws.pair_volume_b(pair) : ws.pair_volume_a(pair);
    if (lift_level == end) lift_side = -1;  // the pair's frame is not below the common frame
  }
  const auto mj = static_cast<std::size_t>(std::max(d.max_joints, 1));
  auto q = [&](int box, int k) -> Interval& { return d.q[static_cast<std::size_t>(box) * mj + static_cast<std::size_t>(k)]; };

  ChainSweep& chain = ws.chain_sweep();
  const auto set_motions = [&](int box) {
    for (int k = 0; k < n; ++k)
      d.motions[d.joints[static_cast<std::size_t>(k)].index()].*d.fields[static_cast<std::size_t>(k)] = q(box, k);
  };
  // The boxes' volumes, copied out of the chain sweep's buffers (which the next sweep of
  // the same side overwrites) with their spreads.
  int volumes = 0;
  const auto volume = [&](int v) {
    const auto u = static_cast<std::size_t>(v);
    return SschView{std::span<const Vec3>(d.volume_points.data() + u * d.cap, d.volume_count[u]), d.volume_radius[u]};
  };
  const auto spreads = [&](int v) { return d.volume_spread.data() + static_cast<std::size_t>(v) * d.levels; };
  const auto keep = [&](SschView v, const double* spread, int levels) {
    const int k = volumes++;
    const auto u = static_cast<std::size_t>(k);
    std::copy(v.points.begin(), v.points.end(), d.volume_points.begin() + static_cast<std::ptrdiff_t>(u * d.cap));
    d.volume_count[u] = v.points.size();
    d.volume_radius[u] = v.radius;
    std::copy(spread, spread + levels, spreads(k));
    return k;
  };
  const auto sweep_side = [&](int side) {
    const SschView v = side == 0 ? chain.sweep(model, ws, bp.a, la, d.motions, 0, d.spread_a.data())
                                 : chain.sweep(model, ws, bp.b, lb, d.motions, 1, d.spread_b.data());
    return keep(v, side == 0 ? d.spread_a.data() : d.spread_b.data(), side == 0 ? la : lb);
  };
  // Records box `box`'s bound (its volumes are kept) and the candidate that moves its
  // volumes most. A sub-box lies in its parent's box, so the parent's bound holds for it
  // too: the larger of the two is kept, and splitting never lowers the pair's bound.
  const auto evaluate = [&](int box, double inherited) {
    const int v[2] = {d.box_volume[static_cast<std::size_t>(2 * box)], d.box_volume[static_cast<std::size_t>(2 * box + 1)]};
    d.result[static_cast<std::size_t>(box)] = ssch_distance(volume(v[0]), volume(v[1]), DistanceOptions{}, nullptr);
    d.in_pair_frame[static_cast<std::size_t>(box)] = 0;
    const double lbd = d.result[static_cast<std::size_t>(box)].lower_bound;
    d.bound[static_cast<std::size_t>(box)] = std::max(lbd >= 0.0 ? lbd : 0.0, inherited);  // NaN becomes 0: it stops
    int best = -1;
    double best_spread = 0.0;
    for (int side = 0; side < 2; ++side) {
      const BodyIndex body = side == 0 ? bp.a : bp.b;
      const double* spread = spreads(v[side]);
      for (int l = 0; l < (side == 0 ? la : lb); ++l) {
        const int k = d.joint_slot[model.path_joint(body, l).index()];
        if (k < 0) continue;
        const Interval& w = q(box, k);
        if (!(w.hi - w.lo > options.min_width) || !(spread[l] > best_spread)) continue;
        best = k;
        best_spread = spread[l];
      }
    }
    d.split[static_cast<std::size_t>(box)] = best;
  };

  // The moving body's volume `v` in the pair's frame against the lifted obstacle, and
  // against its pieces where the whole one is not enough: the larger of the two bounds.
  // Each holds for every configuration of the box, since the lifted obstacle and the
  // union of its pieces contain every inverse motion of the base's whole intervals, of
  // which the box's are a part (docs/subdivision.md#lifted-pairs).
  const auto lifted_check = [&](SschView v) {
    const bool moving_a = lift_side == 0;
    const DistanceResult whole = moving_a ? ssch_distance(v, lifted_obstacle, DistanceOptions{}, nullptr)
                                          : ssch_distance(lifted_obstacle, v, DistanceOptions{}, nullptr);
    if (whole.lower_bound > safety) return whole;
    BoundingBox box;
    const BoundingSphere sphere = bounding_sphere(v, &box);
    DistanceResult least;
    int runs = 0;
    return piece_distance(lifted_pieces(model, ws, pair), v, sphere, box, !moving_a, whole.lower_bound, least, runs)
               ? least
               : whole;
  };

  for (int k = 0; k < n; ++k)
    q(0, k) = motions[d.joints[static_cast<std::size_t>(k)].index()].*d.fields[static_cast<std::size_t>(k)];
  // The candidates' slots are reset for the next pair on every return.
  const auto release_slots = [&] {
    for (int k = 0; k < n; ++k) d.joint_slot[d.joints[static_cast<std::size_t>(k)].index()] = -1;
  };
  d.depth[0] = 0;
  set_motions(0);
  double root_bound = 0.0;
  if (options.lifted_root && lift_side >= 0) {
    const BodyIndex body = lift_side == 0 ? bp.a : bp.b;
    double* spread = lift_side == 0 ? d.spread_a.data() : d.spread_b.data();
    const SschView low = chain.sweep_from(model, body, ws.shape_volume(body), 0, lift_level, d.motions, lift_side, spread, false);
    const DistanceResult lifted = lifted_check(low);
    const bool certified = lifted.lower_bound > safety;
    if (lifted.lower_bound > root_bound) root_bound = lifted.lower_bound;  // NaN is not
    // Certified in the pair's frame: one box. A box that cannot be split ends here too: the
    // sweep on through the base to the common frame costs several times the check in P and
    // hardly ever clears what P did not (docs/speed-scaling.md#pair-checks).
    if (certified || box_limit < 3) {
      out.boxes = 1;
      out.certified = certified;
      out.distance = lifted;
      out.lower_bound = root_bound;
      out.in_pair_frame = true;
      release_slots();
      return out;
    }
  }
  d.box_volume[0] = sweep_side(0);
  d.box_volume[1] = sweep_side(1);
  evaluate(0, root_bound);
  int used = 1;
  OpenBoxes open{d.heap.data(), 0, d.bound.data()};
  int closed_min = -1;  // the nearest box farther than the safety distance
  const auto close_or_open = [&](int box) {
    if (d.bound[static_cast<std::size_t>(box)] > safety) {
      if (closed_min < 0 || d.bound[static_cast<std::size_t>(box)] < d.bound[static_cast<std::size_t>(closed_min)]) closed_min = box;
    } else {
      open.push(box);
    }
  };
  close_or_open(0);
  double (*const now)() = clock_us ? clock_us : steady_now_us;
  while (open.size > 0) {
    const int top = open.data[0];
    if (d.split[static_cast<std::size_t>(top)] < 0 || d.depth[static_cast<std::size_t>(top)] >= options.max_depth) break;
    if (used + 2 > box_limit || now() >= deadline_us) break;
    open.pop();
    const int k = d.split[static_cast<std::size_t>(top)];
    const Interval w = q(top, k);
    const double mid = w.lo + 0.5 * (w.hi - w.lo);  // in [lo, hi]: the halves cover w
    // The split joint's chain: the volume entering the joint is the parent's (the joints
    // below it keep their intervals), swept once for both halves.
    const int side = d.side[static_cast<std::size_t>(k)], level = d.level[static_cast<std::size_t>(k)];
    const BodyIndex body = side == 0 ? bp.a : bp.b;
    const int end = side == 0 ? la : lb;
    SschView entry;
    if (options.reuse_chains) {
      set_motions(top);
      const SschView below = chain.sweep_from(model, body, ws.shape_volume(body), 0, level, d.motions, side, nullptr, false);
      std::copy(below.points.begin(), below.points.end(), d.entry.begin());
      entry = SschView{std::span<const Vec3>(d.entry.data(), below.points.size()), below.radius};
    }
    for (int c = 0; c < 2; ++c) {
      const int box = used++;
      for (int i = 0; i < n; ++i) q(box, i) = q(top, i);
      q(box, k) = c == 0 ? Interval{w.lo, mid} : Interval{mid, w.hi};
      d.depth[static_cast<std::size_t>(box)] = d.depth[static_cast<std::size_t>(top)] + 1;
      out.depth = std::max(out.depth, d.depth[static_cast<std::size_t>(box)]);
      set_motions(box);
      auto& own = d.box_volume[static_cast<std::size_t>(2 * box + side)];
      auto& other = d.box_volume[static_cast<std::size_t>(2 * box + 1 - side)];
      double inherited = d.bound[static_cast<std::size_t>(top)];
      if (options.reuse_chains) {
        double* spread = side == 0 ? d.spread_a.data() : d.spread_b.data();
        const int parent = d.box_volume[static_cast<std::size_t>(2 * top + side)];
        std::copy(spreads(parent), spreads(parent) + level, spread);  // the levels below keep theirs
        other = d.box_volume[static_cast<std::size_t>(2 * top + 1 - side)];
        if (!std::isfinite(entry.radius)) {
          own = keep(SschView{{}, std::numeric_limits<double>::infinity()}, spread, end);  // unbounded: stops
        } else if (side == lift_side && level < lift_level) {
          // Split below the pair's frame: the lifted check first, on the way.
          const SschView low = chain.sweep_from(model, body, entry, level, lift_level, d.motions, side, spread, false);
          const DistanceResult lifted = lifted_check(low);
          if (lifted.lower_bound > safety) {  // the parent's bound is at most the safety distance
            own = keep(low, spread, end);  // certified: never split again, so its spreads are not read
            d.result[static_cast<std::size_t>(box)] = lifted;
            d.in_pair_frame[static_cast<std::size_t>(box)] = 1;
            d.bound[static_cast<std::size_t>(box)] = lifted.lower_bound;
            d.split[static_cast<std::size_t>(box)] = -1;
            close_or_open(box);
            continue;
          }
          if (lifted.lower_bound > inherited) inherited = lifted.lower_bound;  // NaN is not
          own = keep(chain.sweep_from(model, body, low, lift_level, end, d.motions, side, spread), spread, end);
        } else {
          own = keep(chain.sweep_from(model, body, entry, level, end, d.motions, side, spread), spread, end);
        }
      } else {
        own = sweep_side(side);
        other = sweep_side(1 - side);
      }
      evaluate(box, inherited);
      close_or_open(box);
    }
  }

  // The leaves: the open boxes and the closed ones; the nearest is the pair's bound.
  int nearest = open.size > 0 ? open.data[0] : closed_min;
  if (open.size > 0 && closed_min >= 0 && d.bound[static_cast<std::size_t>(closed_min)] < d.bound[static_cast<std::size_t>(nearest)])
    nearest = closed_min;
  out.boxes = used;
  out.certified = open.size == 0;
  out.distance = d.result[static_cast<std::size_t>(nearest)];
  out.lower_bound = d.bound[static_cast<std::size_t>(nearest)];
  out.in_pair_frame = d.in_pair_frame[static_cast<std::size_t>(nearest)] != 0;
  release_slots();
  return out;
}

}  // namespace kinsweep
