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

// The extreme point of every direction: points outer, directions inner, so the inner loop
// vectorises. Built for AVX2 too where the CPU has it (chosen at load time): the same
// multiplies and adds in wider lanes (no FMA contraction in ISO C++), so bit-identical.
// Not under ThreadSanitizer: it instruments the clones' load-time resolver, which then
// runs before the sanitizer's runtime is up and crashes.
#if defined(__SANITIZE_THREAD__)
#define KINSWEEP_NO_CLONES 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define KINSWEEP_NO_CLONES 1
#endif
#endif
#ifdef KINSWEEP_NO_CLONES
#define KINSWEEP_AVX2_CLONES
#else
#define KINSWEEP_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif
KINSWEEP_AVX2_CLONES
void extreme_points(const Vec3* points, std::size_t count, const Vec3& origin, const double* dx, const double* dy,
                    const double* dz, std::size_t cap, double* best, double* index) {
  for (std::size_t i = 1; i < count; ++i) {
    const double x = points[i].x() - origin.x(), y = points[i].y() - origin.y(), z = points[i].z() - origin.z();
    const auto ii = static_cast<double>(i);
    for (std::size_t k = 0; k < cap; ++k) {
      const double sc = dx[k] * x + dy[k] * y + dz[k] * z;
      const bool better = sc > best[k];
      best[k] = better ? sc : best[k];
      index[k] = better ? ii : index[k];
    }
  }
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

PointReducer::PointReducer(std::size_t cap, std::size_t max_count) : cap_(cap) {
  const std::vector<Vec3> d = reduction_directions(cap);
  for (const Vec3& v : d) dx_.push_back(v.x()), dy_.push_back(v.y()), dz_.push_back(v.z());
  best_.assign(cap, 0.0);
  index_.assign(cap, 0);
  kx_.assign(cap, 0.0), ky_.assign(cap, 0.0), kz_.assign(cap, 0.0), d2_.assign(cap, 0.0);
  keep_.assign(max_count, 0);
}

std::size_t PointReducer::reduce(Vec3* points, std::size_t count, double* radius_growth) {
  const std::size_t cap = cap_;
  *radius_growth = 0.0;
  if (count <= cap || cap == 0) return count;
  std::fill(keep_.begin(), keep_.begin() + static_cast<std::ptrdiff_t>(count), 0);
  // Extreme point per direction, points outer and directions inner over contiguous
  // arrays, so the inner loop vectorises. Scores are relative to the first point, which
  // keeps the argmax precise far from the origin; ties go to the lowest index.
  const Vec3 origin = points[0];
  double* best = best_.data();
  double* index = index_.data();  // doubles: same lane width as the scores, so the select vectorises
  const double *dx = dx_.data(), *dy = dy_.data(), *dz = dz_.data();
  std::fill(best, best + cap, 0.0);
  std::fill(index, index + cap, 0.0);
  extreme_points(points, count, origin, dx, dy, dz, cap, best, index);
  for (std::size_t k = 0; k < cap; ++k) keep_[static_cast<std::size_t>(index[k])] = 1;
  // Move kept points to the front (stable), dropped ones behind them.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (keep_[i]) std::swap(points[kept++], points[i]);
  for (std::size_t k = 0; k < kept; ++k) kx_[k] = points[k].x(), ky_[k] = points[k].y(), kz_[k] = points[k].z();
  // e bounds max over dropped p of dist(p, conv(kept)) from above by the distance to
  // the triangle of its three nearest kept points (the triangle lies in the hull):
  // O(n·cap), no hull query in the cycle.
  double e = 0.0;
  double* d2 = d2_.data();
  // Neighbouring points are usually close (an operation writes each input's outputs
  // together), so the last point's triangle often already bounds this one within e: any
  // triangle of kept points lies in their hull, so this only skips work, never tightness.
  bool have_last = false;
  std::size_t l0 = 0, l1 = 0, l2 = 0;
  for (std::size_t i = kept; i < count; ++i) {
    const Vec3& p = points[i];
    if (have_last && e > 0.0 && point_triangle_distance(p, points[l0], points[l1], points[l2]) <= e) continue;
    const double x = p.x(), y = p.y(), z = p.z();
    for (std::size_t k = 0; k < kept; ++k) {
      const double ex = kx_[k] - x, ey = ky_[k] - y, ez = kz_[k] - z;
      d2[k] = ex * ex + ey * ey + ez * ez;
    }
    std::size_t n0 = 0, n1 = 0, n2 = 0;
    double d0 = std::numeric_limits<double>::infinity(), d1 = d0, d2b = d0;
    for (std::size_t k = 0; k < kept; ++k) {
      const double d = d2[k];
      if (d < d0) {
        d2b = d1, n2 = n1, d1 = d0, n1 = n0, d0 = d, n0 = k;
      } else if (d < d1) {
        d2b = d1, n2 = n1, d1 = d, n1 = k;
      } else if (d < d2b) {
        d2b = d, n2 = k;
      }
    }
    if (d0 <= e * e) continue;  // the nearest vertex is close enough already
    double bound = std::sqrt(d0);
    if (kept >= 3) {
      bound = std::min(bound, point_triangle_distance(p, points[n0], points[n1], points[n2]));
      have_last = true, l0 = n0, l1 = n1, l2 = n2;
    }
    else if (kept == 2) bound = std::min(bound, point_segment_distance(p, points[n0], points[n1]));
    e = std::max(e, bound);
  }
  // Slack for rounding in the distances: relative to e and to the coordinates' size.
  double scale = 0.0;
  for (std::size_t k = 0; k < kept; ++k) scale = std::max(scale, points[k].cwiseAbs().maxCoeff());
  *radius_growth = e > 0.0 ? e * (1.0 + 1e-12) + 1e-14 * scale : 0.0;
  return kept;
}

std::size_t reduce_points(Vec3* points, std::size_t count, std::span<const Vec3> directions,
                          unsigned char* /*flags*/, double* radius_growth) {
  PointReducer reducer(directions.size(), count);
  return reducer.reduce(points, count, radius_growth);
}

}  // namespace kinsweep
