// Independent brute-force distances on small point sets, used to check both the Wolfe
// reference (reference_distance.hpp) and ssch_distance where the reference is weak.
// The distance between two polytopes is the minimum over pairs of sub-simplices
// (point–point, point–segment, point–triangle, segment–segment), unless they intersect;
// intersection is decided separately, by Carathéodory: 0 ∈ conv(A − B) iff 0 lies in a
// tetrahedron (or, when A − B is flat, a triangle) of points a_i − b_j.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using Real = long double;
using V = Eigen::Matrix<Real, 3, 1>;

V to_real(const Vec3& p) { return p.cast<Real>(); }

// Ericson, Real-Time Collision Detection, 5.1.2: closest point on segment ab to p.
V closest_on_segment(const V& p, const V& a, const V& b) {
  const V ab = b - a;
  const Real tt = ab.squaredNorm();
  if (tt == 0) return a;
  const Real t = std::clamp<Real>((p - a).dot(ab) / tt, 0, 1);
  return a + t * ab;
}

// Ericson 5.1.5: closest point on triangle abc to p, by Voronoi regions. A degenerate
// (collinear) triangle falls back to its three edges.
V closest_on_triangle(const V& p, const V& a, const V& b, const V& c) {
  const V ab = b - a, ac = c - a;
  const Real area2 = ab.cross(ac).squaredNorm();
  if (area2 <= 1e-30L * ab.squaredNorm() * ac.squaredNorm()) {
    V best = closest_on_segment(p, a, b);
    for (const V& q : {closest_on_segment(p, a, c), closest_on_segment(p, b, c)})
      if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
    return best;
  }
  const V ap = p - a;
  const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const V bp = p - b;
  const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const Real vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const V cp = p - c;
  const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const Real vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const Real va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const Real denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Ericson 5.1.9: distance between segments p1q1 and p2q2 (degenerate ones included).
Real segment_segment(const V& p1, const V& q1, const V& p2, const V& q2) {
  const V d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const Real a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  Real s = 0, t = 0;
  if (a == 0 && e == 0) return r.norm();
  if (a == 0) {
    t = std::clamp<Real>(f / e, 0, 1);
  } else {
    const Real c = d1.dot(r);
    if (e == 0) {
      s = std::clamp<Real>(-c / a, 0, 1);
    } else {
      const Real b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp<Real>((b * f - c * e) / denom, 0, 1) : 0;
      t = (b * s + f) / e;
      if (t < 0)
        t = 0, s = std::clamp<Real>(-c / a, 0, 1);
      else if (t > 1)
        t = 1, s = std::clamp<Real>((b - c) / a, 0, 1);
    }
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

/// Strictly inside the tetrahedron q0..q3 (non-degenerate), by signed volumes.
bool origin_in_tetrahedron(const V& q0, const V& q1, const V& q2, const V& q3) {
  const V e1 = q1 - q0, e2 = q2 - q0, e3 = q3 - q0, o = -q0;
  const Real det = e1.dot(e2.cross(e3));
  if (std::abs(det) <= 1e-24L * e1.norm() * e2.norm() * e3.norm()) return false;
  const Real l1 = o.dot(e2.cross(e3)) / det, l2 = e1.dot(o.cross(e3)) / det,
             l3 = e1.dot(e2.cross(o)) / det;
  return l1 >= 0 && l2 >= 0 && l3 >= 0 && l1 + l2 + l3 <= 1;
}

Real brute_force_distance(const std::vector<Vec3>& a_in, const std::vector<Vec3>& b_in) {
  std::vector<V> a, b, q;
  for (const Vec3& p : a_in) a.push_back(to_real(p));
  for (const Vec3& p : b_in) b.push_back(to_real(p));
  for (const V& pa : a)
    for (const V& pb : b) q.push_back(pa - pb);
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size()),
            nq = static_cast<int>(q.size());

  // Overlap: origin in a tetrahedron of q; a flat q is covered by the triangles below.
  for (int i = 0; i < nq; ++i)
    for (int j = i + 1; j < nq; ++j)
      for (int k = j + 1; k < nq; ++k)
        for (int l = k + 1; l < nq; ++l)
          if (origin_in_tetrahedron(q[i], q[j], q[k], q[l])) return 0;
  Real best = std::numeric_limits<Real>::infinity();
  const V origin = V::Zero();
  for (int i = 0; i < nq; ++i)
    for (int j = i + 1; j < nq; ++j)
      for (int k = j + 1; k < nq; ++k)
        best = std::min(best, closest_on_triangle(origin, q[i], q[j], q[k]).norm());

  // Sub-simplex pairs.
  auto point_vs_features = [&best](const std::vector<V>& pts, const std::vector<V>& other) {
    const int n = static_cast<int>(other.size());
    for (const V& p : pts) {
      for (int i = 0; i < n; ++i) {
        best = std::min(best, (p - other[i]).norm());
        for (int j = i + 1; j < n; ++j) {
          best = std::min(best, (p - closest_on_segment(p, other[i], other[j])).norm());
          for (int k = j + 1; k < n; ++k)
            best =
                std::min(best, (p - closest_on_triangle(p, other[i], other[j], other[k])).norm());
        }
      }
    }
  };
  point_vs_features(a, b);
  point_vs_features(b, a);
  for (int i = 0; i < na; ++i)
    for (int j = i + 1; j < na; ++j)
      for (int k = 0; k < nb; ++k)
        for (int l = k + 1; l < nb; ++l)
          best = std::min(best, segment_segment(a[i], a[j], b[k], b[l]));
  return best;
}

enum class Shape { General, Single, Duplicates, Collinear, Coplanar, NearlyCoplanar };

std::vector<Vec3> random_set(std::mt19937_64& rng, int n, const Vec3& centre, double scale,
                             Shape shape, const Vec3& plane_u, const Vec3& plane_v) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> pts;
  if (shape == Shape::Single) n = 1;
  for (int i = 0; i < n; ++i) {
    switch (shape) {
      case Shape::Collinear:
        pts.push_back(centre + scale * u(rng) * plane_u);
        break;
      case Shape::Coplanar:
        pts.push_back(centre + scale * (u(rng) * plane_u + u(rng) * plane_v));
        break;
      case Shape::NearlyCoplanar:
        pts.push_back(centre + scale * (u(rng) * plane_u + u(rng) * plane_v +
                                        1e-9 * u(rng) * plane_u.cross(plane_v)));
        break;
      case Shape::Duplicates:
        if (i > 0 && u(rng) < 0.5) {
          pts.push_back(pts[std::uniform_int_distribution<int>(0, i - 1)(rng)]);
          break;
        }
        [[fallthrough]];
      default:
        pts.push_back(centre + scale * Vec3(u(rng), u(rng), u(rng)));
    }
  }
  return pts;
}

double set_scale(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0.0;
  for (const Vec3& pa : a)
    for (const Vec3& pb : b) s = std::max(s, (pa - pb).norm());
  return s;
}

struct SmallPair {
  std::vector<Vec3> a, b;
  Shape sa, sb;
  bool thin() const { return sa == Shape::NearlyCoplanar || sb == Shape::NearlyCoplanar; }
};

/// Pairs of 1..4 points of every shape; half of the flat pairs share a plane (so that
/// coplanar overlaps happen), a third are close, a quarter nearly concentric.
SmallPair small_pair(std::mt19937_64& rng, int t) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> size(1, 4), pick_shape(0, 5);
  SmallPair p;
  p.sa = static_cast<Shape>(pick_shape(rng));
  p.sb = static_cast<Shape>(pick_shape(rng));
  const Vec3 pu = Vec3(u(rng), u(rng), u(rng)).normalized();
  const Vec3 pv = pu.unitOrthogonal();
  const bool same_plane = t % 2 == 0;
  const Vec3 ca(u(rng), u(rng), u(rng));
  Vec3 cb = ca + (t % 3 == 0 ? 0.3 : 2.0) * Vec3(u(rng), u(rng), u(rng));
  if (t % 4 == 1) cb = ca + 0.1 * Vec3(u(rng), u(rng), u(rng));
  if (same_plane) cb = ca + u(rng) * pu + u(rng) * pv;
  p.a = random_set(rng, size(rng), ca, 1.0, p.sa, pu, pv);
  p.b = random_set(rng, size(rng), cb, 1.0, p.sb, pu, same_plane ? pv : pv.cross(pu));
  return p;
}

bool is_flat(Shape x) {
  return x == Shape::Coplanar || x == Shape::Collinear || x == Shape::NearlyCoplanar;
}

TEST(ReferenceDistance, MatchesBruteForceOnSmallSets) {
  std::mt19937_64 rng(0x5eed0001);
  double worst = 0.0, worst_thin = 0.0;
  int overlaps = 0, separated = 0, flat = 0, loose = 0;
  const int kPairs = testing::scaled(2000, 600);  // KINSWEEP_TEST_SCALE; guards below are relative
  for (int t = 0; t < kPairs; ++t) {
    const SmallPair p = small_pair(rng, t);
    const double s = set_scale(p.a, p.b);
    const double d_ref = reference_hull_distance(p.a, p.b).distance;
    const double d_bf = static_cast<double>(brute_force_distance(p.a, p.b));
    const double err = std::abs(d_ref - d_bf) / std::max(s, 1e-300);
    if (p.thin()) {
      // Known limitation: on sets 1e-9 thick the Wolfe reference may stop early. Its
      // point is still in the hull, so it errs only upwards, and by less than 1e-9·scale.
      worst_thin = std::max(worst_thin, err);
      loose += err > 1e-12;
      EXPECT_GE(d_ref, d_bf - 1e-12 * s) << "pair " << t;
      EXPECT_LE(err, 1e-9) << "pair " << t << " ref " << d_ref << " brute " << d_bf;
    } else {
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-12) << "pair " << t << " ref " << d_ref << " brute " << d_bf;
    }
    (d_bf == 0.0 ? overlaps : separated)++;
    flat += is_flat(p.sa) && is_flat(p.sb);
  }
  // Hit-rate guards: the sample must contain both outcomes and flat pairs.
  EXPECT_GE(overlaps, kPairs / 50);
  EXPECT_GE(separated, kPairs / 4);
  EXPECT_GE(flat, kPairs / 20);
  std::printf(
      "[reference vs brute force] %d pairs (%d overlapping), worst |Δd|/scale = %.3g; with a "
      "nearly "
      "coplanar set: worst %.3g, %d above 1e-12\n",
      kPairs, overlaps, worst, worst_thin, loose);
}

// ssch_distance against the brute force on the same kind of small sets, including the
// nearly coplanar ones where the Wolfe reference is loose.
TEST(SschDistance, MatchesBruteForceOnSmallSets) {
  std::mt19937_64 rng(0x5eed0003);
  double worst = 0.0, worst_thin = 0.0;
  int overlaps = 0, thin = 0;
  constexpr int kPairs = 3000;
  for (int t = 0; t < kPairs; ++t) {
    const SmallPair p = small_pair(rng, t);
    const double s = set_scale(p.a, p.b);
    const double d_bf = static_cast<double>(brute_force_distance(p.a, p.b));
    const DistanceResult r = ssch_distance({p.a, 0.0}, {p.b, 0.0});
    const double err = std::abs(r.core_distance - d_bf) / std::max(s, 1e-300);
    (p.thin() ? worst_thin : worst) = std::max(p.thin() ? worst_thin : worst, err);
    EXPECT_LE(err, 1e-12) << "pair " << t << " gjk " << r.core_distance << " brute " << d_bf;
    overlaps += r.status == DistanceStatus::Overlap;
    thin += p.thin();
  }
  EXPECT_GE(overlaps, kPairs / 50);
  EXPECT_GE(thin, kPairs / 5);
  std::printf(
      "[ssch_distance vs brute force] %d pairs (%d overlap, %d nearly coplanar), worst |Δd|/scale "
      "= %.3g, "
      "nearly coplanar %.3g\n",
      kPairs, overlaps, thin, worst, worst_thin);
}

// Two-point SSCHs (capsules) in random poses down to near-parallel (angles 1..1e-9 rad),
// against the long-double segment–segment distance. The Wolfe reference is loose here
// (A − B is a sliver parallelogram), so the brute force is the reference.
TEST(SschDistance, CapsulePairsMatchSegmentDistance) {
  std::mt19937_64 rng(0xca95);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  auto unit = [&] { return Vec3(u(rng), u(rng), u(rng)).normalized(); };
  double worst = 0.0;
  for (int t = 0; t < 4000; ++t) {
    const Vec3 c(u(rng), u(rng), u(rng)), d1 = unit();
    Vec3 d2 = unit();
    if (t % 2) d2 = (d1 + std::pow(10.0, -9.0 * u01(rng)) * d2).normalized();  // near-parallel
    const Vec3 off = 0.5 * u01(rng) * unit();
    const std::vector<Vec3> a{c - d1, c + d1}, b{c + off - 0.7 * d2, c + off + 0.9 * d2};
    const double ra = 0.1 * u01(rng), rb = 0.1 * u01(rng);
    // Two long-double estimates, both distances of actual point pairs (upper bounds):
    // Ericson's closed form, and a ternary search on the convex s ↦ dist(a(s), b).
    const V a0 = to_real(a[0]), a1 = to_real(a[1]), b0 = to_real(b[0]), b1 = to_real(b[1]);
    auto to_b = [&](Real s_a) {
      const V x = a0 + s_a * (a1 - a0);
      return (x - closest_on_segment(x, b0, b1)).norm();
    };
    Real lo = 0, hi = 1;
    for (int k = 0; k < 200; ++k) {
      const Real m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
      (to_b(m1) < to_b(m2) ? hi : lo) = to_b(m1) < to_b(m2) ? m2 : m1;
    }
    const double core = static_cast<double>(std::min(segment_segment(a0, a1, b0, b1), to_b(lo)));
    const DistanceResult r = ssch_distance({a, ra}, {b, rb});
    worst = std::max(worst, std::abs(r.core_distance - core));
    EXPECT_NEAR(r.core_distance, core, 1e-9 * core + 4e-12) << "case " << t;
    EXPECT_NEAR(r.distance, std::max(0.0, core - (ra + rb)), 1e-9 * core + 4e-12) << "case " << t;
  }
  std::printf("[capsule pairs vs segment-segment] 4000 pairs, worst |Δd| = %.3g\n", worst);
}

TEST(ReferenceDistance, PointHullMatchesBruteForce) {
  std::mt19937_64 rng(0x5eed0002);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> size(1, 5);
  double worst = 0.0;
  for (int t = 0; t < 2000; ++t) {
    std::vector<Vec3> pts;
    const int n = size(rng);
    for (int i = 0; i < n; ++i) pts.push_back(Vec3(u(rng), u(rng), u(rng)));
    const Vec3 x = 1.5 * Vec3(u(rng), u(rng), u(rng));
    const double d_ref = reference_point_hull_distance(pts, x).distance;
    const double d_bf = static_cast<double>(brute_force_distance(pts, {x}));
    worst = std::max(worst, std::abs(d_ref - d_bf));
    EXPECT_NEAR(d_ref, d_bf, 1e-12) << "case " << t;
  }
  std::printf("[point-hull reference vs brute force] worst |Δd| = %.3g\n", worst);
}

}  // namespace
}  // namespace kinsweep
