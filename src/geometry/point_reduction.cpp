#include "kinsweep/geometry/point_reduction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinsweep/simd/point_kernels.hpp"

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
// multiplies and adds in wider lanes (the avx2 clone has no FMA to contract them into), so
// bit-identical.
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

// The indices of the three points of kept[0..n) nearest to p (fewer when n < 3), nearest
// first; returns the squared distance to the nearest. Reads kx_, ky_, kz_, in SIMD lanes.
double PointReducer::nearest_three(const Vec3& p, std::size_t n, std::size_t nearest[3]) {
  work_.distances += static_cast<double>(n);
  return simd::nearest_three(kx_.data(), ky_.data(), kz_.data(), n, p, nearest);
}

namespace {

// The distance from p to the triangle of those three points (segment or point for fewer),
// at most sqrt(d0): an upper bound of its distance to their hull.
double nearest_triangle_bound(const Vec3& p, const Vec3* kept, std::size_t n, const std::size_t nearest[3], double d0) {
  if (n >= 3) return std::min(std::sqrt(d0), point_triangle_distance(p, kept[nearest[0]], kept[nearest[1]], kept[nearest[2]]));
  if (n == 2) return std::min(std::sqrt(d0), point_segment_distance(p, kept[nearest[0]], kept[nearest[1]]));
  return std::sqrt(d0);
}

}  // namespace

double PointReducer::triangle_bound(const Vec3& p, const Vec3* kept, std::size_t n) {
  std::size_t nearest[3];
  const double d0 = nearest_three(p, n, nearest);
  work_.roots += 1, work_.triangles += n >= 2 ? 1 : 0;
  return nearest_triangle_bound(p, kept, n, nearest, d0);
}

double PointReducer::Work::flops() const {
  // A score is a dot product (5), a shift 3 subtractions, a squared distance 8 (3 sub,
  // 3 mul, 2 add); the triangle distance's interior-point path (Ericson
  // 5.1.5, as point_triangle_distance above) is 81.
  return 5.0 * scores + 3.0 * shifts + 8.0 * distances + 81.0 * triangles + roots + squares;
}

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
  kx_.assign(cap, 0.0), ky_.assign(cap, 0.0), kz_.assign(cap, 0.0);
  keep_.assign(max_count, 0);
  score_.assign(max_count, 0.0);
  order_.assign(max_count, 0);
}

PointReducer::PointReducer(std::size_t cap, std::size_t max_count, HullBound tighten, int max_tighten)
    : PointReducer(cap, max_count) {
  tighten_ = tighten;
  max_tighten_ = tighten ? max_tighten : 0;
}

// e bounds max over dropped p of dist(p, conv(kept)) from above by the distance to the
// triangle of its three nearest kept points (the triangle lies in the hull): O(n·cap), no
// hull query. Neighbouring points are usually close (an operation writes each input's
// outputs together), so the last point's triangle often already bounds this one within
// e: any triangle of kept points lies in their hull, so this only skips work.
double PointReducer::triangle_pass(const Vec3* points, std::size_t kept, std::size_t count) {
  double e = 0.0;
  bool have_last = false;
  std::size_t last[3] = {0, 0, 0};
  for (std::size_t i = kept; i < count; ++i) {
    const Vec3& p = points[i];
    if (have_last && e > 0.0) {
      work_.triangles += 1;
      if (point_triangle_distance(p, points[last[0]], points[last[1]], points[last[2]]) <= e) continue;
    }
    std::size_t nearest[3];
    const double d0 = nearest_three(p, kept, nearest);
    work_.squares += 1;
    if (d0 <= e * e) continue;  // the nearest vertex is close enough already
    if (kept >= 3) std::copy(nearest, nearest + 3, last), have_last = true;
    work_.roots += 1, work_.triangles += kept >= 2 ? 1 : 0;
    e = std::max(e, nearest_triangle_bound(p, points, kept, nearest, d0));
  }
  return e;
}

// Every dropped point's triangle bound into score_, and order_ = the dropped positions.
void PointReducer::score_dropped(const Vec3* points, std::size_t kept, std::size_t count) {
  for (std::size_t i = kept; i < count; ++i) {
    score_[i] = triangle_bound(points[i], points, kept);
    order_[i - kept] = static_cast<int>(i);
  }
}

std::size_t PointReducer::reduce(Vec3* points, std::size_t count, double* radius_growth, bool fill) {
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
  work_.shifts += static_cast<double>(count - 1);
  work_.scores += static_cast<double>(count - 1) * static_cast<double>(cap);
  for (std::size_t k = 0; k < cap; ++k) keep_[static_cast<std::size_t>(index[k])] = 1;
  // Move kept points to the front (stable), dropped ones behind them.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (keep_[i]) std::swap(points[kept++], points[i]);
  const auto load_kept = [&] {
    for (std::size_t k = 0; k < kept; ++k) kx_[k] = points[k].x(), ky_[k] = points[k].y(), kz_[k] = points[k].z();
  };
  load_kept();
  double e = triangle_pass(points, kept, count);
  const auto worse = [&](int x, int y) { return score_[x] > score_[y] || (score_[x] == score_[y] && x < y); };

  // Directions often share an extreme point, leaving slots under the cap. When the growth
  // is large against the kept points' extent (kFillShare), those slots keep the dropped
  // points the kept hull bounds worst, and the rest is measured against the larger hull.
  // Only then: more points cost every later joint and distance query. Ties by index.
  if (fill && kept < cap && e > 0.0 && count <= kFillCount * cap) {
    Vec3 lo = points[0], hi = points[0];
    for (std::size_t k = 1; k < kept; ++k) lo = lo.cwiseMin(points[k]), hi = hi.cwiseMax(points[k]);
    const double enough = kFillShare * (hi - lo).maxCoeff();
    if (e > enough) {
      score_dropped(points, kept, count);
      int* order = order_.data();
      const std::size_t dropped = count - kept;
      std::size_t more = std::min(cap - kept, dropped);
      std::nth_element(order, order + more - 1, order + dropped, worse);
      // Only points bounded worse than `enough`: each kept point costs later work.
      std::sort(order, order + more, worse);
      while (more > 0 && !(score_[static_cast<std::size_t>(order[more - 1])] > enough)) --more;
      // keep_ is indexed by position now: the partition above moved the points.
      std::fill(keep_.begin() + static_cast<std::ptrdiff_t>(kept), keep_.begin() + static_cast<std::ptrdiff_t>(count), 0);
      for (std::size_t k = 0; k < more; ++k) keep_[static_cast<std::size_t>(order[k])] = 1;
      for (std::size_t i = kept; i < count; ++i)
        if (keep_[i]) std::swap(points[kept++], points[i]);
      load_kept();
      e = triangle_pass(points, kept, count);
    }
  }

  // Hull queries for the max_tighten points with the worst triangle bounds: e becomes the
  // largest of their tightened bounds and the other points' triangle bounds.
  if (max_tighten_ > 0 && kept < count && e > 0.0) {
    score_dropped(points, kept, count);
    int* order = order_.data();
    const std::size_t dropped = count - kept;
    const std::size_t queried = std::min(static_cast<std::size_t>(max_tighten_), dropped);
    e = 0.0;
    if (queried < dropped) {
      std::nth_element(order, order + queried, order + dropped, worse);
      e = score_[static_cast<std::size_t>(order[queried])];  // the worst point not queried
    }
    tighten_state_ = Vec3::Zero();
    const std::span<const Vec3> kept_points(points, kept);
    for (std::size_t k = 0; k < queried; ++k) {
      const auto i = static_cast<std::size_t>(order[k]);
      if (score_[i] <= e) continue;
      work_.hull_queries += 1;
      e = std::max(e, std::min(score_[i], tighten_(&tighten_state_, points[i], kept_points)));
    }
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
