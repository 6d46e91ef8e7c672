#include "kinsweep/tree/chain_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/joints/vehicle.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/tree/swept_volumes.hpp"

namespace kinsweep {

const JointOperation& swept_operation(const JointOperation& op, std::size_t count, std::size_t cap) {
  const JointOperation* one = op.one_point_variant();
  return one && cap != 0 && count * static_cast<std::size_t>(op.max_points()) > cap ? *one : op;
}

double reduction_hull_bound(void* state, const Vec3& x, std::span<const Vec3> kept) {
  DistanceCache cache{*static_cast<Vec3*>(state)};
  const DistanceResult d = ssch_distance(SschView{std::span<const Vec3>(&x, 1), 0.0}, SschView{kept, 0.0}, DistanceOptions{}, &cache);
  *static_cast<Vec3*>(state) = cache.direction;
  // witness_b is Σλ·kept: inside the hull to a few ulps of the coordinates.
  const double scale = std::max(x.cwiseAbs().maxCoeff(), d.witness_b.cwiseAbs().maxCoeff());
  return (x - d.witness_b).norm() * (1.0 + 1e-12) + 1e-14 * scale;
}

ChainSweep::ChainSweep(std::size_t capacity, std::size_t cap, int hull_queries, bool fill)
    : cap_(cap), fill_(fill), reducer_(cap, capacity, reduction_hull_bound, hull_queries) {
  for (auto& side : buffer_)
    for (auto& b : side) b.assign(capacity, Vec3::Zero());
}

SschView ChainSweep::sweep(const Model& model, const SweptVolumes& ws, BodyIndex body, int level,
                           std::span<const JointMotion> motions, int which, double* spread) {
  return sweep_from(model, body, ws.shape_volume(body), 0, level, motions, which, spread);
}

SschView ChainSweep::sweep_from(const Model& model, BodyIndex body, SschView v, int from_level, int to_level,
                                std::span<const JointMotion> motions, int which, double* spread, bool chain_end) {
  auto& bufs = buffer_[which];
  // Without buffers (a workspace without subdivision): an unbounded volume, which stops.
  if (bufs[0].size() < v.points.size()) return SschView{{}, std::numeric_limits<double>::infinity()};
  int cur = 0;
  if (v.points.data() != bufs[cur].data()) std::copy(v.points.begin(), v.points.end(), bufs[cur].begin());
  std::size_t count = v.points.size();
  double radius = v.radius;
  for (int l = from_level; l < to_level; ++l) {
    const JointIndex j = model.path_joint(body, l);
    const Joint& joint = model.joint(j);
    const JointMotion& m = motions[j.index()];
    const Vec3* in = bufs[cur].data();
    Vec3* out = bufs[1 - cur].data();
    double s = 0.0, rho = 0.0;
    PointSweep r{static_cast<int>(count), 0.0};
    if (joint.op) {
      if (joint.kind == JointKind::Revolute) {
        // Points in the child frame, the axis through its origin.
        double far = 0.0;
        for (std::size_t k = 0; k < count; ++k) far = std::max(far, (in[k] - in[k].dot(joint.axis) * joint.axis).squaredNorm());
        s = (m.q.hi - m.q.lo) * std::sqrt(far);
      } else if (joint.kind == JointKind::Vehicle) {
        // A point at ρ from the vehicle's z axis travels at most max|s| + max|α|·ρ along an
        // arc, times the part of the arc.
        double far = 0.0;
        for (std::size_t k = 0; k < count; ++k) far = std::max(far, in[k].head<2>().squaredNorm());
        rho = std::sqrt(far);
        s = (m.fraction.hi - m.fraction.lo) *
            (std::max(std::abs(m.s.lo), std::abs(m.s.hi)) + std::max(std::abs(m.alpha.lo), std::abs(m.alpha.hi)) * rho);
        // A travel direction the operation does not sweep (the cycle refuses it): unbounded, which stops.
        if (!joint.op->covers_travel(m.phi)) return SschView{{}, std::numeric_limits<double>::infinity()};
      } else if (joint.kind == JointKind::Prismatic) {
        s = m.q.hi - m.q.lo;
      }
      const JointOperation& op = swept_operation(*joint.op, count, cap_);
      // Buffers too small for this chain (sized for another): unbounded, which stops.
      if (count * static_cast<std::size_t>(op.max_points()) > bufs[0].size())
        return SschView{{}, std::numeric_limits<double>::infinity()};
      SweepTask task{std::span<const Vec3>(in, count), out, {}};
      // A part of a vehicle's arc (the subdivision's boxes): the whole arc of the part
      // from where it starts.
      JointMotion part;
      Isometry X_start;
      if (joint.kind == JointKind::Vehicle && vehicle_arc_part(m, &part, &X_start)) {
        const Isometry X_parent_start = joint.X_parent_joint * X_start;
        op.sweep_batch(part, &X_parent_start, std::span<SweepTask>(&task, 1));
        // The part's motions stay within max|s| of the points' reach (|X_veh(σ, a)·y|_xy
        // <= |σ| + |y_xy|), whose volume reaches ρ + radius.
        const double reach = rho + radius + std::max(std::abs(part.s.lo), std::abs(part.s.hi));
        task.result.radius += vehicle_arc_part_slack(m, reach);
      } else {
        op.sweep_batch(m, &joint.X_parent_joint, std::span<SweepTask>(&task, 1));
      }
      r = task.result;
    } else {
      for (std::size_t k = 0; k < count; ++k) out[k] = joint.X_parent_joint * in[k];
    }
    if (spread) spread[l] = s;
    double growth = 0.0;
    // Filled at the last level only: a filled volume would cost every joint after it.
    count = reducer_.reduce(out, static_cast<std::size_t>(r.count), &growth, fill_ && chain_end && l + 1 == to_level);
    radius = radius + r.radius + growth;  // summed as sweep() does: bit-identical volumes
    cur = 1 - cur;
  }
  return SschView{std::span<const Vec3>(bufs[cur].data(), count), radius};
}

}  // namespace kinsweep
