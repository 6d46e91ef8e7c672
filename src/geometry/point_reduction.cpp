#include "kinsweep/geometry/point_reduction.hpp"

#include <algorithm>
#include <cmath>

#include <limits>

namespace kinsweep {

namespace {

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Distance from p to triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return point_segment_distance(p, a, b);
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return point_segment_distance(p, a, c);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) return point_segment_distance(p, b, c);
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) return std::min({point_segment_distance(p, a, b), point_segment_distance(p, a, c),
                                     point_segment_distance(p, b, c)});  // degenerate triangle
  const double v = vb / sum, w = vc / sum;
  return (p - (a + v * ab + w * ac)).norm();
}

}  // namespace

std::vector<Vec3> reduction_directions(std::size_t count) {
  // Fibonacci sphere: near-uniform and deterministic.
  std::vector<Vec3> d;
  d.reserve(count);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(count);
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(i);
    d.emplace_back(rho * std::cos(phi), rho * std::sin(phi), z);
  }
  return d;
}

std::size_t reduce_points(Vec3* points, std::size_t count, std::span<const Vec3> directions,
                          unsigned char* keep, double* radius_growth) {
  const std::size_t cap = directions.size();
  *radius_growth = 0.0;
  if (count <= cap) return count;
  std::fill(keep, keep + count, 0);
  // Scores relative to the first point keep the argmax precise far from the origin.
  const Vec3 origin = points[0];
  for (std::size_t k = 0; k < cap; ++k) {
    const Vec3& d = directions[k];
    std::size_t best = 0;
    double best_score = 0.0;
    for (std::size_t i = 1; i < count; ++i) {
      const double s = d.dot(points[i] - origin);
      if (s > best_score) best_score = s, best = i;
    }
    keep[best] = 1;
  }
  // Move kept points to the front (stable), dropped ones behind them.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (keep[i]) std::swap(points[kept++], points[i]);
  // e bounds max over dropped p of dist(p, conv(kept)) from above by the distance to
  // the triangle of its three nearest kept points (the triangle lies in the hull):
  // O(n·cap), no hull query in the cycle.
  double e = 0.0;
  for (std::size_t i = kept; i < count; ++i) {
    const Vec3& p = points[i];
    std::size_t n0 = 0, n1 = 0, n2 = 0;
    double d0 = std::numeric_limits<double>::infinity(), d1 = d0, d2 = d0;
    for (std::size_t k = 0; k < kept; ++k) {
      const double d = (p - points[k]).squaredNorm();
      if (d < d0) {
        d2 = d1, n2 = n1, d1 = d0, n1 = n0, d0 = d, n0 = k;
      } else if (d < d1) {
        d2 = d1, n2 = n1, d1 = d, n1 = k;
      } else if (d < d2) {
        d2 = d, n2 = k;
      }
    }
    if (d0 <= e * e) continue;  // the nearest vertex is close enough already
    double bound = std::sqrt(d0);
    if (kept >= 3) bound = std::min(bound, point_triangle_distance(p, points[n0], points[n1], points[n2]));
    else if (kept == 2) bound = std::min(bound, point_segment_distance(p, points[n0], points[n1]));
    e = std::max(e, bound);
  }
  // Slack for rounding in the distances: relative to e and to the coordinates' size.
  double scale = 0.0;
  for (std::size_t k = 0; k < kept; ++k) scale = std::max(scale, points[k].cwiseAbs().maxCoeff());
  *radius_growth = e > 0.0 ? e * (1.0 + 1e-12) + 1e-14 * scale : 0.0;
  return kept;
}

}  // namespace kinsweep
