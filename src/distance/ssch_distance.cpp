#include "kinsweep/distance/ssch_distance.hpp"

#include <algorithm>
#include <cmath>

#include "gjk.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/support.hpp"

namespace kinsweep {
namespace {

/// Two single points (two spheres): what GJK would return after its first query, which
/// is already exact, without the second query that only confirms it.
gjk::Output point_point(const Vec3& p_a, const Vec3& p_b, const DistanceOptions& options) {
  gjk::Output g;
  g.v = p_a - p_b;
  g.vv = g.v.squaredNorm();
  g.lower_bound = std::sqrt(g.vv);
  g.max_w_l1 = g.v.lpNorm<1>();
  g.a = p_a;
  g.b = p_b;
  g.iterations = 1;
  const double abs_tol = options.absolute_tolerance;
  g.status = g.vv > abs_tol * abs_tol ? DistanceStatus::Converged : DistanceStatus::Overlap;
  return g;
}

}  // namespace

// Coal-style radius handling: GJK runs on the cores conv(a), conv(b) and the radii are
// subtracted at the end, d = max(0, d_core − r_a − r_b); sphere sweeping never enters the
// kernel. See docs/distance.md.
DistanceResult ssch_distance(SschView a, SschView b, const DistanceOptions& options,
                             DistanceCache* cache) {
  if (a.points.empty() || b.points.empty()) throw Error("ssch_distance: empty point set");

  // First search direction: the cached A→B direction, else p_b0 − p_a0, else +x.
  Vec3 n_AB = cache ? cache->direction : Vec3::Zero();
  if (!(n_AB.squaredNorm() > 0.0) || !n_AB.allFinite()) n_AB = b.points[0] - a.points[0];
  if (!(n_AB.squaredNorm() > 0.0)) n_AB = Vec3::UnitX();

  const gjk::Output g = (a.points.size() == 1 && b.points.size() == 1)
                            ? point_point(a.points[0], b.points[0], options)
                            : gjk::closest_points(PointSetSupport{a.points},
                                                  PointSetSupport{b.points}, Vec3(-n_AB), options);

  DistanceResult r;
  r.status = g.status;
  r.iterations = g.iterations;
  r.witness_a = g.a;
  r.witness_b = g.b;
  if (g.status == DistanceStatus::Overlap) return r;  // all distances 0, direction 0

  const double radii = a.radius + b.radius;
  // v̂·w is exact only up to rounding of the support scores and of the dot product;
  // this margin covers both (docs/distance.md, "Lower bound").
  const double margin = 16.0 * gjk::kEps * (g.score_extent + g.max_w_l1 + radii);
  const double lower = std::max(0.0, g.lower_bound - radii - margin);

  r.core_distance = std::sqrt(g.vv);
  r.direction = g.v * (-1.0 / r.core_distance);
  if (g.status == DistanceStatus::Converged) {
    r.distance = std::max(0.0, r.core_distance - radii);
    r.lower_bound = std::min(lower, r.distance);
  } else {
    r.distance = lower;
    r.lower_bound = lower;
  }
  if (r.core_distance > radii) {  // witnesses on the SSCH surfaces
    r.witness_a += a.radius * r.direction;
    r.witness_b -= b.radius * r.direction;
  }
  if (cache) cache->direction = r.direction;
  return r;
}

}  // namespace kinsweep
