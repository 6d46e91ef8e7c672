// Shared helpers of the sensing tests: random clouds and bodies, and the brute-force
// reference distance over the raw point balls (Wolfe point-to-hull, long double).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep::testing::sensing {

using Rng = std::mt19937_64;

inline double uni(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

inline Vec3 uni_vec(Rng& rng, double lo, double hi) { return Vec3(uni(rng, lo, hi), uni(rng, lo, hi), uni(rng, lo, hi)); }

inline Vec3 unit(Rng& rng) {
  std::normal_distribution<double> g;
  Vec3 v(g(rng), g(rng), g(rng));
  return v / v.norm();
}

/// A random cloud of one of several shapes: a uniform box, a noisy wavy surface (a
/// depth frame), a few tight clusters, or a sparse line.
inline std::vector<Vec3> random_cloud(Rng& rng, int n, double size) {
  std::vector<Vec3> pts;
  pts.reserve(n);
  const int kind = static_cast<int>(rng() % 4);
  const Vec3 o = uni_vec(rng, -0.5, 0.5);
  std::vector<Vec3> centers;
  for (int c = 0; c < 4; ++c) centers.push_back(o + uni_vec(rng, -size, size));
  const Vec3 dir = unit(rng);
  for (int i = 0; i < n; ++i) {
    Vec3 p;
    switch (kind) {
      case 0:
        p = o + uni_vec(rng, -size, size);
        break;
      case 1: {
        const double x = uni(rng, -size, size), y = uni(rng, -size, size);
        p = o + Vec3(x, y, 0.2 * size * std::sin(7.0 * x / size) * std::cos(5.0 * y / size) + uni(rng, -0.002, 0.002));
        break;
      }
      case 2:
        p = centers[rng() % centers.size()] + 0.05 * size * unit(rng) * uni(rng, 0.0, 1.0);
        break;
      default:
        p = o + uni(rng, -size, size) * dir + uni_vec(rng, -0.003, 0.003);
        break;
    }
    pts.push_back(p);
  }
  return pts;
}

/// A random SSCH body of 1..max_points points near the cloud.
inline Ssch random_body(Rng& rng, int max_points, double spread) {
  Ssch s;
  const int n = 1 + static_cast<int>(rng() % max_points);
  const Vec3 c = uni_vec(rng, -spread, spread);
  const double size = uni(rng, 0.0, 0.3);
  for (int i = 0; i < n; ++i) s.points.push_back(c + uni_vec(rng, -size, size));
  s.radius = (rng() % 4 == 0) ? 0.0 : uni(rng, 0.0, 0.1);
  return s;
}

/// The true distance between the body and the nearest point ball grown by inflation.
inline double brute_force(const Ssch& body, std::span<const Vec3> points, double point_radius,
                          double inflation = 0.0) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& p : points) {
    const double d = reference_point_hull_distance(body.points, p).distance;
    best = std::min(best, std::max(0.0, d - body.radius - point_radius - inflation));
  }
  return best;
}

/// Rounding allowance of a comparison with the reference (both sides are computed in
/// floating point; the references docs/distance.md compares with are this loose).
inline double tol(double d) { return 1e-9 * d + 1e-11; }

}  // namespace kinsweep::testing::sensing
