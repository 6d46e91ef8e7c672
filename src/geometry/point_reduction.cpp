#include "kinsweep/geometry/point_reduction.hpp"

#include <algorithm>
#include <cmath>

#include <limits>

namespace kinsweep {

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
  // the nearest kept point: O(n·cap), no hull query in the cycle.
  double e = 0.0;
  for (std::size_t i = kept; i < count; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < kept && nearest > e; ++k) nearest = std::min(nearest, (points[i] - points[k]).norm());
    e = std::max(e, nearest);
  }
  // A little slack for the rounding of the distance itself.
  *radius_growth = e > 0.0 ? e * (1.0 + 1e-12) + 1e-15 : 0.0;
  return kept;
}

}  // namespace kinsweep
