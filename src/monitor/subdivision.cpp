#include "kinsweep/monitor/subdivision.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "kinsweep/joints/vehicle.hpp"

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

// The interval a box splits of a joint of kind `kind` under motion `m` (null: none): a
// revolute or prismatic joint's coordinate; a vehicle's part of its braking arcs where
// vehicle_arc_part() applies, else its heading change. Q_circ (eq. (21)) over s × A is the
// union over A = ∪ A_i and over the arcs' parts, and every vehicle operation covers Q_circ
// of the box it is given, so the halves cover the motions as a coordinate's halves do
// (docs/subdivision.md#vehicles).
Interval JointMotion::*split_field(const JointMotion& m, JointKind kind) {
  switch (kind) {
    case JointKind::Revolute:
    case JointKind::Prismatic: return &JointMotion::q;
    case JointKind::Vehicle:
      return splits_vehicle_arcs(m) ? &JointMotion::fraction : &JointMotion::alpha;
    default: return nullptr;
  }
}

}  // namespace

SubdivisionResult subdivide_pair(const Model& model, Workspace& ws, int pair, double safety,
                                 const SubdivisionOptions& options, int box_limit, double deadline_us,
                                 double (*clock_us)()) {
  SubdivisionResult out;
  SubdivisionScratch& d = ws.subdivision();
  box_limit = std::min({box_limit, options.max_boxes, d.max_boxes});
  if (box_limit < 1) return out;
  const BodyPair& bp = model.pairs()[static_cast<std::size_t>(pair)];
  const int la = ws.pair_level_a(pair), lb = ws.pair_level_b(pair);
  const auto joints = model.joints();
  const auto frames = model.frames();
  const auto motions = ws.motions();
  const auto joint_below = [&](int body, int level) {
    return frames[static_cast<std::size_t>(model.body_path(body)[static_cast<std::size_t>(level)])].parent_joint;
  };

  // The candidates: the moving 1-DOF joints and the vehicles of the two chains (disjoint
  // below the lowest common frame). Their motions are copied; a box sets one interval of each.
  int n = 0;
  for (int side = 0; side < 2; ++side) {
    const int body = side == 0 ? bp.a : bp.b;
    for (int l = 0; l < (side == 0 ? la : lb); ++l) {
      const int j = joint_below(body, l);
      d.motions[static_cast<std::size_t>(j)] = motions[static_cast<std::size_t>(j)];
      Interval JointMotion::*field = split_field(motions[static_cast<std::size_t>(j)], joints[static_cast<std::size_t>(j)].kind);
      if (field && joints[static_cast<std::size_t>(j)].op && d.joint_slot[static_cast<std::size_t>(j)] < 0) {
        d.joint_slot[static_cast<std::size_t>(j)] = n;
        d.fields[static_cast<std::size_t>(n)] = field;
        d.side[static_cast<std::size_t>(n)] = side;
        d.level[static_cast<std::size_t>(n)] = l;
        d.joints[static_cast<std::size_t>(n++)] = j;
      }
    }
  }
  const auto mj = static_cast<std::size_t>(std::max(d.max_joints, 1));
  auto q = [&](int box, int k) -> Interval& { return d.q[static_cast<std::size_t>(box) * mj + static_cast<std::size_t>(k)]; };

  ChainSweep& chain = ws.chain_sweep();
  const auto set_motions = [&](int box) {
    for (int k = 0; k < n; ++k)
      d.motions[static_cast<std::size_t>(d.joints[static_cast<std::size_t>(k)])].*d.fields[static_cast<std::size_t>(k)] = q(box, k);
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
    const double lbd = d.result[static_cast<std::size_t>(box)].lower_bound;
    d.bound[static_cast<std::size_t>(box)] = std::max(lbd >= 0.0 ? lbd : 0.0, inherited);  // NaN becomes 0: it stops
    int best = -1;
    double best_spread = 0.0;
    for (int side = 0; side < 2; ++side) {
      const int body = side == 0 ? bp.a : bp.b;
      const double* spread = spreads(v[side]);
      for (int l = 0; l < (side == 0 ? la : lb); ++l) {
        const int k = d.joint_slot[static_cast<std::size_t>(joint_below(body, l))];
        if (k < 0) continue;
        const Interval& w = q(box, k);
        if (!(w.hi - w.lo > options.min_width) || !(spread[l] > best_spread)) continue;
        best = k;
        best_spread = spread[l];
      }
    }
    d.split[static_cast<std::size_t>(box)] = best;
  };

  for (int k = 0; k < n; ++k)
    q(0, k) = motions[static_cast<std::size_t>(d.joints[static_cast<std::size_t>(k)])].*d.fields[static_cast<std::size_t>(k)];
  d.depth[0] = 0;
  set_motions(0);
  d.box_volume[0] = sweep_side(0);
  d.box_volume[1] = sweep_side(1);
  evaluate(0, 0.0);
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
    const int body = side == 0 ? bp.a : bp.b, end = side == 0 ? la : lb;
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
      if (options.reuse_chains) {
        double* spread = side == 0 ? d.spread_a.data() : d.spread_b.data();
        const int parent = d.box_volume[static_cast<std::size_t>(2 * top + side)];
        std::copy(spreads(parent), spreads(parent) + level, spread);  // the levels below keep theirs
        const SschView v = std::isfinite(entry.radius)
                               ? chain.sweep_from(model, body, entry, level, end, d.motions, side, spread)
                               : SschView{{}, std::numeric_limits<double>::infinity()};  // unbounded: stops
        own = keep(v, spread, end);
        other = d.box_volume[static_cast<std::size_t>(2 * top + 1 - side)];
      } else {
        own = sweep_side(side);
        other = sweep_side(1 - side);
      }
      evaluate(box, d.bound[static_cast<std::size_t>(top)]);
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
  for (int k = 0; k < n; ++k) d.joint_slot[static_cast<std::size_t>(d.joints[static_cast<std::size_t>(k)])] = -1;
  return out;
}

}  // namespace kinsweep
