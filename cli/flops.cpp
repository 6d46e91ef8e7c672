#include "flops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/joints/location.hpp"
#include "kinsweep/joints/orientation.hpp"
#include "kinsweep/joints/prismatic.hpp"
#include "kinsweep/joints/revolute.hpp"
#include "kinsweep/joints/vehicle.hpp"

namespace kinsweep::cli {
namespace {

// Every count below mirrors the corresponding code in src/joints/*.cpp,
// src/tree/sweep.cpp, src/tree/workspace.cpp and src/geometry/point_reduction.cpp,
// branch by branch. Costs of shared pieces:
constexpr double kDot = 5;         // 3 mul + 2 add
constexpr double kNorm = 6;        // dot + sqrt
constexpr double kCross = 9;       // 6 mul + 3 sub
constexpr double kMatVec = 15;     // 9 mul + 6 add
constexpr double kTransform = 18;  // mat-vec + translation
constexpr double kHalfPi = 0.5 * std::numbers::pi;

// ---- revolute.cpp: an ArcPlan per motion (plan_arc), then ArcPlan::apply per point --

// Circle(axis, p): c = (a·p)a (dot + 3), e1 = p − c (3), e2 = a × e1, rho = |e1|.
constexpr double kCircle = kDot + 3 + 3 + kCross + kNorm;
// ArcPlan::add(θ, radial, tangential): cos, sin, two 2-term combinations.
constexpr double kPlanAdd = 2 + 3 + 3;
// One planned point c + A·e1 + B·e2.
constexpr double kArcPoint = 3 + 3 + 6;

enum class Arc { Circ1, Circ2, CircN };

struct ArcPlanCount {
  enum class Kind { Point, Arc, Ball } kind = Kind::Point;
  double flops = 0.0;  // planning, once per motion
  int count = 0;       // points per input point
};

ArcPlanCount arc_plan_flops(Arc type, int n, int max_subarcs, const Interval& q) {
  ArcPlanCount r;
  const double lo = std::min(q.lo, q.hi);
  const double width = std::max(q.lo, q.hi) - lo;
  r.flops = 1;  // width
  if (!(width > 0.0)) {
    r.flops += kPlanAdd;
    r.count = 1;
    return r;
  }
  const int k = revolute_subarcs(width);
  if (k > max_subarcs) {
    r.kind = ArcPlanCount::Kind::Ball;
    return r;
  }
  r.kind = ArcPlanCount::Kind::Arc;
  r.flops += 2;  // psi = min(width, 2π) / (2k)
  double per_arc = 0.0, radius = 0.0;
  switch (type) {
    case Arc::Circ1:
      per_arc = 1 + 1 + kPlanAdd;  // θ0 + ψ, cos ψ, add()
      radius = 1;                  // sin ψ
      r.count = k;
      break;
    case Arc::Circ2:
      per_arc = 2 + 1 + 2 * (1 + 1 + kPlanAdd);  // cos(ψ/2), sin ψ, 2 × (θ0 + ψ, h², add())
      radius = 2 + 1;                            // sin(ψ/2), s²
      r.count = 2 * k;
      break;
    case Arc::CircN:
      // χ = ψ/(N−1), cos(χ/2), sin χ, radial = h²/cos χ; end vertices (θ0 + χ, h², add();
      // θ0 + 2ψ − χ, h², add()); N − 2 interior vertices (θ0 + 2χi, add()).
      per_arc = 1 + 2 + 1 + 3 + (1 + 1 + kPlanAdd) + (3 + 1 + kPlanAdd) + (n - 2) * (3 + kPlanAdd);
      radius = 2 + 1 + 1;  // ψ/2/(N−1), sin, s²
      r.count = n * k;
      break;
  }
  r.flops += k * (3 + per_arc) + radius;  // θ0 = lo + 2ψj per sub-arc
  return r;
}

// ArcPlan::apply(axis, p): points written and flops.
std::pair<int, double> arc_point_flops(const ArcPlanCount& plan, const Vec3& axis, const Vec3& p) {
  double f = kCircle;
  if (plan.kind == ArcPlanCount::Kind::Ball) return {1, f};
  if (plan.kind == ArcPlanCount::Kind::Arc) {
    f += kNorm + 1;  // rho <= 1e-12·|c|
    const Vec3 c = axis.dot(p) * axis;
    if ((p - c).norm() <= 1e-12 * c.norm()) return {1, f};
  }
  return {plan.count, f + plan.count * kArcPoint + 1};  // points, factor·rho
}

// ---- vehicle.cpp -------------------------------------------------------------------

double sinc_flops(double x) { return std::abs(x) < 1e-4 ? 3 : 2; }
double veh_flops(double alpha) { return 1 + sinc_flops(0.5 * alpha) + 1 + 2 + 2 + 2; }  // X_veh(s, α)
constexpr double kPlanarApply = 8;  // Planar * p
constexpr double kRotateZ = 2 + 6;  // cos, sin, 2 × (2 mul + 1 add)

Interval ordered(const Interval& i) { return {std::min(i.lo, i.hi), std::max(i.lo, i.hi)}; }

struct CircPlanCount {
  bool fallback = false;
  int corners = 0, segments = 0;
  double flops = 0.0;
};

// plan_vehicle_circ(L, max_subarcs, s, alpha).
CircPlanCount circ_plan_flops(int L, int max_subarcs, const Interval& s_in, const Interval& a_in) {
  CircPlanCount r;
  const Interval s = ordered(s_in), alpha = ordered(a_in);
  const double a_ext = std::max(std::abs(alpha.lo), std::abs(alpha.hi));
  const double k = std::clamp(std::ceil(a_ext / (L * kHalfPi)), 1.0, double(max_subarcs));
  const int segments = L * static_cast<int>(k);
  r.flops = 2 + 2;  // a_ext/(L·π/2); a_ext/(L·k)
  r.fallback = a_ext / (L * k) > 2.0 * std::numbers::pi / 3.0 || segments > 64;
  if (r.fallback) return r;
  r.segments = segments;
  const double s_vals[2] = {s.lo, s.hi};
  const double a_vals[2] = {alpha.lo, alpha.hi};
  const int ns = s.lo == s.hi ? 1 : 2;
  const int na = alpha.lo == alpha.hi ? 1 : 2;
  for (int i = 0; i < ns; ++i) {
    for (int j = 0; j < na; ++j) {
      const double si = s_vals[i], aj = a_vals[j];
      if (si == 0.0 && aj == 0.0) continue;
      ++r.corners;
      r.flops += veh_flops(aj);                   // end
      r.flops += 2 + veh_flops(aj / segments);    // first
      r.flops += 3;                               // tan(α/2/n)
      for (int l = 1; l < segments; ++l) r.flops += 4 + veh_flops(l * aj / segments);  // along
    }
  }
  r.flops += 2 + 2 + 3 + 2;  // half, sh, radius_const, radius_rho
  return r;
}

// CircPlan::apply(p): hypot, per corner the end point, d, the apex u and the motions
// along, then the radius.
std::pair<int, double> circ_point_flops(const CircPlanCount& plan) {
  if (plan.fallback) return {1, 2};
  const double per_corner = kPlanarApply + (kPlanarApply + 3) + 10 + kPlanarApply * (plan.segments - 1);
  return {1 + plan.corners * (1 + plan.segments), 1 + plan.corners * per_corner + 2};
}

// Circ2::apply on one point (plan + apply), as vehicle_x calls it.
struct Circ2Call {
  double flops = 0.0;
  int points = 0;
  bool ball = false;  // the fallback ball with radius rho > 0
};
Circ2Call circ2_call(int max_subarcs, const Interval& q, const Vec3& p) {
  const ArcPlanCount plan = arc_plan_flops(Arc::Circ2, 2, max_subarcs, q);
  const auto [points, f] = arc_point_flops(plan, Vec3::UnitZ(), p);
  Circ2Call c{plan.flops + f, points, false};
  if (points == 1 && plan.kind != ArcPlanCount::Kind::Point) c.ball = Vec3(p.x(), p.y(), 0.0).norm() > 0.0;
  return c;
}

// vehicle_x(arc, motion, phi, p), the arc being Circ2 about z with capacity min(c, 2).
OperationFlops vehicle_x_flops(int max_subarcs, const JointMotion& m, const Interval& phi, const Vec3& p) {
  const int c = std::min(max_subarcs, 2);
  const Interval alpha = ordered(m.alpha), s = ordered(m.s), ph = ordered(phi);
  const Interval heading{std::min(0.0, alpha.lo), std::max(0.0, alpha.hi)};
  const double s_max = std::max(0.0, s.hi), s_min = std::min(0.0, s.lo);
  OperationFlops r;
  const Circ2Call a = circ2_call(c, heading, p);
  r.flops = a.flops + 2;  // A; the direction interval
  const Interval dir{ph.lo + heading.lo, ph.hi + heading.hi};
  int nd = 1;
  for (const double side : {s_max, s_min}) {
    if (side == 0.0) continue;
    const Circ2Call d = circ2_call(c, dir, Vec3(side, 0.0, 0.0));
    r.flops += d.flops;
    if (d.points == 1 && d.ball) {
      nd = 1;
      break;
    }
    nd += d.points;
  }
  r.points = a.points * nd;
  r.flops += 3.0 * r.points + 1;  // A ⊕ D sums, radius
  return r;
}

// VehicleCircOmni::apply(motion, p): per travel direction a rotated VehicleCirc.
OperationFlops circ_omni_flops(const VehicleCircOmni& o, const JointMotion& m, const Vec3& p) {
  OperationFlops r;
  const Interval phi = ordered(m.phi), s = ordered(m.s);
  const double s_ext = std::max(std::abs(s.lo), std::abs(s.hi));
  const double w = phi.hi - phi.lo;
  r.flops = 1;  // w
  int mdir = 0;
  if (w > 0.0 && s_ext > 0.0) {
    r.flops += 1;
    mdir = static_cast<int>(std::clamp(std::ceil(w / kHalfPi), 1.0, double(o.max_subarcs())));
  }
  for (int k = 0; k <= mdir; ++k) {
    if (mdir != 0) r.flops += 3;  // φ_k
    r.flops += kRotateZ;          // R_z(−φ_k)·p
    const CircPlanCount plan = circ_plan_flops(o.segments(), o.max_subarcs(), s, m.alpha);
    const auto [points, f] = circ_point_flops(plan);
    r.flops += plan.flops + f;
    if (plan.fallback) {
      r.points = 1;
      return r;
    }
    r.flops += kRotateZ * points;  // mapped back
    r.points += points - (k > 0 ? 1 : 0);
  }
  (void)p;
  if (mdir > 0) r.flops += 8;  // radius of the directions in between
  return r;
}

// Per-point apply() of the operations without a batch form.
OperationFlops point_flops(const JointOperation& op, const JointMotion& m, const Vec3& p) {
  if (dynamic_cast<const Trans1*>(&op)) return {8 + 2, 1, true};  // p + mid·a; |width|/2
  if (dynamic_cast<const Trans2*>(&op))
    return m.q.hi == m.q.lo ? OperationFlops{6, 1, true} : OperationFlops{12, 2, true};
  if (dynamic_cast<const Trans3D1*>(&op)) return {3, 1, true};
  if (dynamic_cast<const Rot3D1*>(&op)) {
    const double beta = std::abs(m.angle_error);
    const double base = kMatVec + kNorm;  // p* = R p, |p|
    if (beta == 0.0 || p.norm() == 0.0 || beta >= kHalfPi) return {base, 1, true};
    return {base + 1 + 3 + 2, 1, true};  // cos β, cos β·p*, |p|·sin β
  }
  if (dynamic_cast<const Rot3D4*>(&op)) {
    const double beta = std::abs(m.angle_error);
    const double base = kMatVec + kNorm;  // p* = R p, |p*|
    if (beta == 0.0 || (m.rotation * p).norm() == 0.0) return {base, 1, true};
    if (beta >= Rot3D4::ball_switch_angle()) return {base + kNorm, 1, true};
    // e1 (cross, normalise to |p*|), e2 (cross, /n), f1..f3, centre, 4 corners, radius.
    const double f3 = beta <= kHalfPi ? 1 : 0;
    return {base + kCross + (kNorm + 1 + 3) + (kCross + 3) + (2 + 1 + 1 + f3) + 3 + 4 * 9 + (kNorm + 1), 4, true};
  }
  if (const auto* o = dynamic_cast<const VehicleCircOmni*>(&op)) return circ_omni_flops(*o, m, p);
  if (const auto* o = dynamic_cast<const VehicleX*>(&op)) return vehicle_x_flops(o->max_subarcs(), m, Interval{0.0, 0.0}, p);
  if (const auto* o = dynamic_cast<const VehicleXOmni*>(&op)) return vehicle_x_flops(o->max_subarcs(), m, m.phi, p);
  return {0.0, 0, false};
}

}  // namespace

OperationFlops operation_flops(const JointOperation& op, const JointMotion& m, std::span<const Vec3> in) {
  OperationFlops r;
  // Batch forms: the plan once per call, then the per-point part.
  const auto arc = [&](Arc type, int n, const Vec3& axis, int max_subarcs) {
    const ArcPlanCount plan = arc_plan_flops(type, n, max_subarcs, m.q);
    r.flops = plan.flops;
    for (const Vec3& p : in) {
      const auto [points, f] = arc_point_flops(plan, axis, p);
      r.points += points;
      r.flops += f;
    }
    return r;
  };
  if (const auto* o = dynamic_cast<const Circ1*>(&op)) return arc(Arc::Circ1, 1, o->axis(), o->max_subarcs());
  if (const auto* o = dynamic_cast<const Circ2*>(&op)) return arc(Arc::Circ2, 2, o->axis(), o->max_subarcs());
  if (const auto* o = dynamic_cast<const CircN*>(&op))
    return arc(Arc::CircN, o->points_per_arc(), o->axis(), o->max_subarcs());
  if (const auto* o = dynamic_cast<const VehicleCirc*>(&op)) {
    const CircPlanCount plan = circ_plan_flops(o->segments(), o->max_subarcs(), m.s, m.alpha);
    const auto [points, f] = circ_point_flops(plan);
    r.flops = plan.flops + f * static_cast<double>(in.size());
    r.points = points * static_cast<int>(in.size());
    return r;
  }
  // The default apply_all: apply() point by point.
  for (const Vec3& p : in) {
    const OperationFlops one = point_flops(op, m, p);
    if (!one.known) return {0.0, 0, false};
    r.flops += one.flops;
    r.points += one.points;
  }
  return r;
}

namespace {

// point_reduction.cpp, point_segment_distance and point_triangle_distance: the same
// arithmetic (the values steer the replay), adding their flops to *f.
double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b, double* f) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  *f += 3 + 5 + (len2 > 0.0 ? 9 : 0) + 6 + 3 + kNorm;
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

double triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double* f) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  *f += 9 + 2 * kDot;
  if (d1 <= 0.0 && d2 <= 0.0) return *f += kNorm, ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  *f += 3 + 2 * kDot;
  if (d3 >= 0.0 && d4 <= d3) return *f += kNorm, bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  *f += 3;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return segment_distance(p, a, b, f);
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  *f += 3 + 2 * kDot;
  if (d6 >= 0.0 && d5 <= d6) return *f += kNorm, cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  *f += 3;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return segment_distance(p, a, c, f);
  const double va = d3 * d6 - d5 * d4;
  *f += 3;
  if (va <= 0.0) {
    *f += 1;
    if (d4 - d3 >= 0.0) {
      *f += 1;
      if (d5 - d6 >= 0.0) return segment_distance(p, b, c, f);
    }
  }
  const double sum = va + vb + vc;
  *f += 2;
  if (!(sum > 0.0))
    return std::min({segment_distance(p, a, b, f), segment_distance(p, a, c, f), segment_distance(p, b, c, f)});
  const double v = vb / sum, w = vc / sum;
  *f += 2 + 12 + 3 + kNorm;
  return (p - (a + v * ab + w * ac)).norm();
}

}  // namespace

double reduction_flops(const Vec3* points_in, std::size_t count, std::size_t cap) {
  if (cap == 0 || count <= cap) return 0.0;
  // Extreme point per direction: p_i − p_0 once per point, then a dot product per
  // direction.
  double flops = static_cast<double>(count - 1) * (3 + kDot * static_cast<double>(cap));
  // The reducer itself leaves the kept points in front and the dropped ones behind them
  // in the order its error loop visits them, which the replay below follows.
  std::vector<Vec3> points(points_in, points_in + count);
  double growth = 0.0;
  const std::size_t kept = reduce_points(points.data(), count, reduction_directions(cap), nullptr, &growth);
  // Per dropped point: squared distances to every kept point, its three nearest, then
  // the distance to their triangle unless the nearest one is within the running bound.
  double e = 0.0;
  for (std::size_t i = kept; i < count; ++i) {
    const Vec3& p = points[i];
    std::size_t n0 = 0, n1 = 0, n2 = 0;
    double d0 = std::numeric_limits<double>::infinity(), d1 = d0, d2 = d0;
    for (std::size_t k = 0; k < kept; ++k) {
      const Vec3 ex = points[k] - p;
      const double d = ex.x() * ex.x() + ex.y() * ex.y() + ex.z() * ex.z();
      if (d < d0) {
        d2 = d1, n2 = n1, d1 = d0, n1 = n0, d0 = d, n0 = k;
      } else if (d < d1) {
        d2 = d1, n2 = n1, d1 = d, n1 = k;
      } else if (d < d2) {
        d2 = d, n2 = k;
      }
    }
    flops += static_cast<double>(kept) * (3 + kDot) + 1;  // squared distances; e²
    if (d0 <= e * e) continue;
    double bound = std::sqrt(d0);
    flops += 1;
    if (kept >= 3) bound = std::min(bound, triangle_distance(p, points[n0], points[n1], points[n2], &flops));
    else if (kept == 2) bound = std::min(bound, segment_distance(p, points[n0], points[n1], &flops));
    e = std::max(e, bound);
  }
  if (e > 0.0) flops += 3;  // growth with its slack
  return flops;
}

namespace {

}  // namespace

SweepFlops count_sweep_flops(const Model& model, const Workspace& motions_ws, std::size_t cap,
                             const Workspace* ws_check) {
  SweepFlops f;
  const auto bodies = model.bodies();
  const auto frames = model.frames();
  const auto joints = model.joints();
  const auto motions = motions_ws.motions();
  const std::vector<Vec3> directions = reduction_directions(cap);
  std::vector<Vec3> in, out;
  std::vector<unsigned char> flags;
  double growth = 0.0;
  const auto reduce = [&](std::vector<Vec3>& pts) {
    if (cap == 0 || pts.size() <= cap) return;
    flags.resize(pts.size());
    pts.resize(reduce_points(pts.data(), pts.size(), directions, flags.data(), &growth));
  };
  // One operation on `in` into `out`, counted.
  const auto operate = [&](const JointOperation& op, const JointMotion& m) {
    const OperationFlops of = operation_flops(op, m, in);
    if (!of.known && f.known) {
      f.known = false;
      f.unknown_operation = op.name();
    }
    f.operations += of.flops;
    f.operation_inputs += in.size();
    out.resize(in.size() * static_cast<std::size_t>(op.max_points()));
    const PointSweep ps = op.apply_all(m, in, out.data());
    out.resize(static_cast<std::size_t>(ps.count));
    if (of.known && of.points != ps.count) ++f.mismatched_operations;
  };
  // The volume `out` done: counted, reduced, bounded.
  const auto finish = [&]() {
    f.points_out += out.size();
    f.radii += 2;
    if (cap != 0 && out.size() > cap) {
      f.reductions += reduction_flops(out.data(), out.size(), cap);
      ++f.reduced_volumes;
      reduce(out);
    }
    // bounding_sphere (workspace.cpp): box centre, farthest squared distance, radius.
    f.bounds += 6 + (3 + kDot) * static_cast<double>(out.size()) + 3;
  };
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto path = model.body_path(static_cast<int>(b));
    in = bodies[b].shape.points;
    reduce(in);  // set-up, not counted
    for (std::size_t level = 1; level < path.size() && motions_ws.has_volume(static_cast<int>(b), static_cast<int>(level));
         ++level) {
      const int j = frames[static_cast<std::size_t>(path[level - 1])].parent_joint;
      const Joint& joint = joints[static_cast<std::size_t>(j)];
      if (!joint.op) {
        out.resize(in.size());
        for (std::size_t k = 0; k < in.size(); ++k) out[k] = joint.X_parent_joint * in[k];
      } else {
        const JointOperation* op = &kinsweep::swept_operation(*joint.op, in.size(), cap);  // as sweep() does
        if (op != joint.op.get()) ++f.one_point_substitutions;
        operate(*op, motions[static_cast<std::size_t>(j)]);
        for (Vec3& p : out) p = joint.X_parent_joint * p;
      }
      f.transforms += kTransform * static_cast<double>(out.size());
      finish();
      if (ws_check && static_cast<int>(level) < ws_check->levels(static_cast<int>(b)) &&
          ws_check->has_volume(static_cast<int>(b), static_cast<int>(level)) &&
          ws_check->volume(static_cast<int>(b), static_cast<int>(level)).points.size() != out.size())
        ++f.mismatched_volumes;
      std::swap(in, out);
    }
  }
  // Lifted volumes (the workspace's own inputs): the transform into the joint frame
  // first, then the operation under the inverse motion.
  for (const Workspace::LiftStep& s : motions_ws.lift_steps()) {
    const SschView from = motions_ws.lifted_volume(s.from);
    in.assign(from.points.begin(), from.points.end());
    for (Vec3& p : in) p = s.X_joint_parent * p;
    f.transforms += kTransform * static_cast<double>(in.size());
    const Joint& joint = joints[static_cast<std::size_t>(s.joint)];
    if (joint.op) {
      JointMotion m = motions[static_cast<std::size_t>(s.joint)];
      joint.op->invert(m);
      operate(*joint.op, m);
    } else {
      out = in;
    }
    finish();
  }
  f.total = f.operations + f.transforms + f.reductions + f.bounds + f.radii;
  return f;
}

}  // namespace kinsweep::cli
