#include "kinsweep/sensing/cloud_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinsweep/distance/ssch_distance.hpp"

namespace kinsweep {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// max(0, x − s) computed so that it never exceeds the exact value: s rounded up by
/// 2ε, the difference shrunk by 2ε (fl(a − b) errs by ε relative to a − b).
double minus_certified(double x, double s) {
  if (s == 0.0) return std::max(0.0, x);
  return std::max(0.0, (x - s * (1.0 + 2.0 * kEps)) * (1.0 - 2.0 * kEps));
}

/// The body's box (points ± radius, rounded outward) and what the traversal needs.
struct Query {
  SschView body;
  Vec3 lo, hi;
  double inflation;
  /// A cell or node whose bound exceeds best + slack cannot beat best: the cell value
  /// (GJK's certified lower bound) is below the true distance by at most GJK's
  /// tolerance, which this covers (docs/sensing.md#exactness).
  double slack_abs;
  /// Separating slab along the direction u of the best cell found so far: for any
  /// unit u, dist(body, X) >= min_{x∈X} u·x − (max_k u·p_k + r) (docs/realtime.md,
  /// support gap). Near-ties under a flat face are then cleared without GJK.
  bool has_slab = false;
  Vec3 u = Vec3::Zero();
  double support = 0.0;  ///< max_k u·p_k + r
  double support_scale = 0.0;  ///< max_k ‖p_k‖₁ + r: bounds the rounding of the support
};

void set_slab(Query& q, const Vec3& u) {
  if (!(u.squaredNorm() > 0.5) || !u.allFinite()) return;
  double best = -std::numeric_limits<double>::infinity(), scale = 0.0;
  for (const Vec3& p : q.body.points) {
    best = std::max(best, u.dot(p));
    scale = std::max(scale, p.lpNorm<1>());
  }
  q.has_slab = true;
  q.u = u;
  q.support = best + q.body.radius;
  q.support_scale = scale + q.body.radius;
}

/// The slab bound of a set whose smallest u·x is m (computed from coordinates of size
/// <= x_scale), grown by `grow`: 8ε of everything covers the dot products, the
/// support and |u| = 1 ± ε.
double slab_bound(const Query& q, double m, double x_scale, double grow) {
  const double margin = 8.0 * kEps * (x_scale + q.support_scale + grow);
  return minus_certified(m - q.support - margin, grow);
}

/// Lower bound of the distance from the body's box to a point set within [lo, hi]:
/// the gap of the boxes, shrunk by 4ε for the norm's rounding, minus `grow`.
double box_bound(const Query& q, const Vec3& lo, const Vec3& hi, double grow) {
  double g2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    // Each difference is rounded relative to itself (both operands exact).
    const double g = std::max({0.0, lo[k] - q.hi[k], q.lo[k] - hi[k]});
    g2 += g * g;
  }
  double b = minus_certified(std::sqrt(g2) * (1.0 - 4.0 * kEps), grow);
  if (q.has_slab) {
    double m = 0.0, scale = 0.0;
    for (int k = 0; k < 3; ++k) {
      m += q.u[k] >= 0.0 ? q.u[k] * lo[k] : q.u[k] * hi[k];
      scale += std::max(std::abs(lo[k]), std::abs(hi[k]));
    }
    b = std::max(b, slab_bound(q, m, scale, grow));
  }
  return b;
}

double cell_bound(const Query& q, const CellBall& c) {
  double g2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double g = std::max({0.0, c.center[k] - q.hi[k], q.lo[k] - c.center[k]});
    g2 += g * g;
  }
  double b = minus_certified(std::sqrt(g2) * (1.0 - 4.0 * kEps), c.radius + q.inflation);
  if (q.has_slab) b = std::max(b, slab_bound(q, q.u.dot(c.center), c.center.lpNorm<1>(), c.radius + q.inflation));
  return b;
}

/// One support query from the best witness towards the cell: for u = unit(c − w),
/// d(body, ball) >= u·c − max_k u·p_k − r − R. It costs one pass over the body's points
/// (GJK takes several) and clears most cells near the best one without GJK.
double witness_bound(const Query& q, const CellBall& c, const Vec3& witness) {
  Vec3 u = c.center - witness;
  const double len = u.norm();
  if (!(len > 0.0)) return 0.0;
  u /= len;
  double h = -kInf, scale = 0.0;
  for (const Vec3& p : q.body.points) {
    h = std::max(h, u.dot(p));
    scale = std::max(scale, p.lpNorm<1>());
  }
  const double grow = c.radius + q.inflation;
  const double margin = 8.0 * kEps * (c.center.lpNorm<1>() + scale + q.body.radius + grow);
  return minus_certified(u.dot(c.center) - h - q.body.radius - margin, grow);
}

struct CellValue {
  double distance;
  Vec3 witness_body, witness_cloud;
  Vec3 direction;  ///< unit, body towards cell; zero when they overlap
};

/// The exact SSCH distance from the body to one cell ball grown by the inflation, as
/// GJK's certified lower bound (never above the true distance).
CellValue cell_value(const Query& q, const CellBall& c) {
  const DistanceResult r = ssch_distance(q.body, SschView{std::span<const Vec3>(&c.center, 1), c.radius});
  CellValue v;
  v.distance = minus_certified(r.lower_bound, q.inflation);
  if (!(v.distance >= 0.0)) v.distance = 0.0;  // NaN: STOP
  v.witness_body = r.witness_a;
  v.witness_cloud = r.witness_b;
  v.direction = r.direction;
  if (q.inflation > 0.0 && v.distance > 0.0) v.witness_cloud -= q.inflation * r.direction;
  return v;
}

/// Validates the query; false for anything that is not a finite, well-formed body.
bool make_query(SschView body, double inflation, double cell_scale, Query& q) {
  if (body.points.empty() || !(body.radius >= 0.0) || !std::isfinite(body.radius) || !(inflation >= 0.0) ||
      std::isnan(inflation)) {
    return false;
  }
  Vec3 lo = body.points[0], hi = body.points[0];
  bool finite = true;
  for (const Vec3& p : body.points) {
    finite &= std::isfinite(p.x()) & std::isfinite(p.y()) & std::isfinite(p.z());
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!finite) return false;
  q.body = body;
  for (int k = 0; k < 3; ++k) {
    q.lo[k] = std::nextafter(lo[k] - body.radius, -kInf);
    q.hi[k] = std::nextafter(hi[k] + body.radius, kInf);
  }
  q.inflation = inflation;
  // GJK's tolerance: 1e-12 relative to the core distance (<= distance + radii) and
  // 16ε of the extents and of the difference vectors (docs/distance.md).
  q.slack_abs = 1e-12 * ((hi - lo).lpNorm<1>() + body.radius + cell_scale) + 1e-13;
  return std::isfinite(q.lo.sum() + q.hi.sum());
}

/// A bound shrunk by GJK's tolerance: every cell value under a box or ball bound b is at
/// least shrink(b), since the value is below the true distance (>= b) by at most it.
double shrink(const Query& q, double b) { return b - 1e-9 * b - q.slack_abs; }

CloudDistance stop_result() {
  CloudDistance r;
  r.distance = 0.0;
  r.exact = false;
  return r;
}

}  // namespace

CloudQueryScratch::CloudQueryScratch(int max_depth)
    : max_depth_(std::max(1, max_depth)),
      stack_(static_cast<std::size_t>(max_depth_) + 2),
      stack_bound_(static_cast<std::size_t>(max_depth_) + 2) {}

CloudDistance cloud_distance(SschView body, const ObstacleCloud& cloud, const CloudQueryOptions& options,
                             CloudQueryScratch& scratch) {
  Query q;
  if (!make_query(body, options.inflation, cloud.resolution() * 2.0 + cloud.point_radius(), q))
    return stop_result();
  CloudDistance out;
  if (cloud.empty()) return out;
  if (cloud.depth() > scratch.max_depth_) return stop_result();

  const auto cells = cloud.cells();
  const auto nodes = cloud.nodes();
  // NaN stop_above: never stop early (the exact distance is always safe).
  const double stop_above = std::isnan(options.stop_above) ? kInf : options.stop_above;
  const long max_exact = options.max_exact < 0 ? std::numeric_limits<long>::max() : options.max_exact;
  // What is within `tol` of best is left with its bound; 0 keeps the exact search (the
  // comparisons against best - 0 are those against best).
  const double tol = options.exact_within > 0.0 ? options.exact_within : 0.0;
  const double stop_below = std::isnan(options.stop_at_or_below) ? -kInf : options.stop_at_or_below;

  double best = kInf;
  // Smallest bound of what was left unexamined (stop_above or max_exact): the result
  // is min(best, left) and exact iff nothing left could beat best.
  double left = kInf;
  int* stack = scratch.stack_.data();
  double* bound = scratch.stack_bound_.data();
  int top = 0;
  stack[top] = 0;
  bound[top] = box_bound(q, nodes[0].lo, nodes[0].hi, q.inflation);
  ++top;
  bool limit_hit = false;

  while (top > 0) {
    if (best <= stop_below) {
      // Found one near enough: what is left keeps its bounds (the nodes on the stack).
      for (int i = 0; i < top; ++i) left = std::min(left, shrink(q, bound[i]));
      break;
    }
    --top;
    const int ni = stack[top];
    // (Re-bounding a node with a slab found since it was pushed cost more than it saved.)
    const ObstacleCloud::Node& node = nodes[ni];
    const double nb = shrink(q, bound[top]);
    if (nb > best - tol) {  // nothing inside can beat best (by more than tol)
      if (nb <= best) left = std::min(left, nb);
      continue;
    }
    if (nb > stop_above || limit_hit) {
      left = std::min(left, nb);
      continue;
    }
    ++out.nodes_visited;
    if (node.left < 0) {
      for (int i = node.begin; i < node.begin + node.count; ++i) {
        const double cb = shrink(q, cell_bound(q, cells[i]));
        if (cb > best - tol) {
          if (cb <= best) left = std::min(left, cb);
          continue;
        }
        if (cb > stop_above || out.cells_checked >= max_exact) {
          limit_hit |= out.cells_checked >= max_exact;
          left = std::min(left, cb);
          continue;
        }
        if (out.cell >= 0) {
          const double wb = shrink(q, witness_bound(q, cells[i], out.witness_body));
          if (wb > best - tol) {
            if (wb <= best) left = std::min(left, wb);
            continue;
          }
        }
        ++out.cells_checked;
        const CellValue v = cell_value(q, cells[i]);
        if (v.distance < best) {
          best = v.distance;
          out.cell = i;
          out.witness_body = v.witness_body;
          out.witness_cloud = v.witness_cloud;
          set_slab(q, v.direction);
        }
        if (best <= stop_below) {  // the rest of this leaf keeps the leaf's bound
          if (i + 1 < node.begin + node.count) left = std::min(left, nb);
          break;
        }
      }
      continue;
    }
    const int a = node.left, b = node.right;
    const double ba = box_bound(q, nodes[a].lo, nodes[a].hi, q.inflation);
    const double bb = box_bound(q, nodes[b].lo, nodes[b].hi, q.inflation);
    // Push the farther child first: the nearer one is examined next (depth first),
    // which finds a small best early and prunes the most.
    if (ba < bb) {
      stack[top] = b, bound[top] = bb, ++top;
      stack[top] = a, bound[top] = ba, ++top;
    } else {
      stack[top] = a, bound[top] = ba, ++top;
      stack[top] = b, bound[top] = bb, ++top;
    }
  }

  // Something left unexamined could beat best: report its bound, flagged.
  if (left < best) {
    out.exact = false;
    out.distance = std::max(0.0, left);
  } else {
    out.distance = best;
  }
  if (std::isnan(out.distance)) return stop_result();
  return out;
}

CloudDistance cloud_distance_reference(SschView body, const ObstacleCloud& cloud, double inflation) {
  Query q;
  if (!make_query(body, inflation, cloud.resolution() * 2.0 + cloud.point_radius(), q)) return stop_result();
  CloudDistance out;
  const auto cells = cloud.cells();
  for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
    ++out.cells_checked;
    const CellValue v = cell_value(q, cells[i]);
    if (v.distance < out.distance) {
      out.distance = v.distance;
      out.cell = i;
      out.witness_body = v.witness_body;
      out.witness_cloud = v.witness_cloud;
    }
  }
  return out;
}

}  // namespace kinsweep
