#include "support/containment.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "kinsweep/distance/reference_distance.hpp"

namespace kinsweep::testing {

namespace {

// A 3-vector over any scalar type (long double, __float128): Eigen has no NumTraits
// for __float128.
template <class R>
struct V {
  R x = 0, y = 0, z = 0;
  V operator+(const V& o) const { return {x + o.x, y + o.y, z + o.z}; }
  V operator-(const V& o) const { return {x - o.x, y - o.y, z - o.z}; }
  friend V operator*(R s, const V& v) { return {s * v.x, s * v.y, s * v.z}; }
  R dot(const V& o) const { return x * o.x + y * o.y + z * o.z; }
};

template <class R>
V<R> cross(const V<R>& a, const V<R>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Minimum-norm point of the affine hull of the simplex q[idx[0..m)] (m <= 4), if it lies
// in the simplex (all barycentric weights >= 0). Returns false for degenerate or
// outside solutions; a lower-dimensional subset then covers the case. Barycentric
// weights come from signed areas and volumes (Ericson, Real-Time Collision Detection
// 3.4), whose error grows like the simplex's aspect ratio, not its square as with
// normal equations. `out` is an explicit convex combination of the points, so it lies
// in their hull whatever the rounding.
template <class R>
bool simplex_min_norm(const V<R>* q, const int* idx, int m, V<R>& out) {
  const R eps = std::is_same_v<R, __float128> ? R(1e-60) : R(1e-36);
  R w[4];
  if (m == 1) {
    out = q[idx[0]];
    return true;
  }
  const V<R>& a = q[idx[0]];
  const V<R>& b = q[idx[1]];
  if (m == 2) {
    const V<R> d = b - a;
    const R dd = d.dot(d);
    if (!(dd > 0)) return false;
    w[1] = -a.dot(d) / dd;
    w[0] = 1 - w[1];
  } else if (m == 3) {
    const V<R>& c = q[idx[2]];
    const V<R> n = cross(b - a, c - a);
    const R nn = n.dot(n);
    if (!(nn > eps * (b - a).dot(b - a) * (c - a).dot(c - a))) return false;
    // Weights of the origin's projection onto the plane: signed sub-areas over n·n.
    w[0] = cross(b, c).dot(n) / nn;
    w[1] = cross(c, a).dot(n) / nn;
    w[2] = cross(a, b).dot(n) / nn;
  } else {
    const V<R>& c = q[idx[2]];
    const V<R>& d = q[idx[3]];
    const V<R> ab = b - a, ac = c - a, ad = d - a;
    const R vol = ab.dot(cross(ac, ad));
    const R edges = ab.dot(ab) * ac.dot(ac) * ad.dot(ad);
    if (!(vol * vol > eps * edges)) return false;
    // Weights of the origin: signed sub-volumes over the volume.
    w[0] = b.dot(cross(c, d)) / vol;
    w[1] = -a.dot(cross(ac, ad)) / vol;
    w[2] = -ab.dot(cross(a, ad)) / vol;
    w[3] = -ab.dot(cross(ac, a)) / vol;
  }
  R sum = 0;
  for (int i = 0; i < m; ++i) {
    if (!(w[i] >= 0)) return false;
    sum += w[i];
  }
  if (!(sum > 0)) return false;
  out = V<R>{};
  for (int i = 0; i < m; ++i) out = out + (w[i] / sum) * q[idx[i]];
  return true;
}

template <class R>
R sqrt_r(R v) {
  if constexpr (std::is_same_v<R, __float128>) {
    // Newton from the long-double root: two steps reach quad precision.
    if (!(v > 0)) return 0;
    R r = std::sqrt(static_cast<long double>(v));
    r = (r + v / r) / 2;
    return (r + v / r) / 2;
  } else {
    return std::sqrt(v);
  }
}

// GJK (Gilbert–Johnson–Keerthi) on explicit points with brute-force sub-simplex solves.
template <class R>
HullDistance hull_distance_in(std::span<const Vec3> points, const Vec3& x) {
  const int n = static_cast<int>(points.size());
  thread_local std::vector<V<R>> q;
  q.resize(n);
  for (int i = 0; i < n; ++i)
    q[i] = {R(points[i].x()) - R(x.x()), R(points[i].y()) - R(x.y()), R(points[i].z()) - R(x.z())};

  int simplex[4];
  int m = 1;
  simplex[0] = 0;
  for (int i = 1; i < n; ++i)
    if (q[i].dot(q[i]) < q[simplex[0]].dot(q[simplex[0]])) simplex[0] = i;
  V<R> v = q[simplex[0]];

  for (int iter = 0; iter < 100 && m < 4 && v.dot(v) > 0; ++iter) {
    int w = 0;
    for (int i = 1; i < n; ++i)
      if (q[i].dot(v) < q[w].dot(v)) w = i;
    bool known = false;
    for (int i = 0; i < m; ++i) known |= simplex[i] == w;
    if (known) break;  // the support plane through v holds no new point: optimal
    // Closest point of conv(simplex ∪ {w}) over every subset holding w.
    int cand[4];
    for (int i = 0; i < m; ++i) cand[i] = simplex[i];
    cand[m] = w;
    V<R> best_v = v;
    int best[4], best_m = 0;
    for (int mask = 1; mask < (1 << (m + 1)); ++mask) {
      if (!(mask & (1 << m))) continue;
      int idx[4], k = 0;
      for (int i = 0; i <= m; ++i)
        if (mask & (1 << i)) idx[k++] = cand[i];
      V<R> y;
      if (!simplex_min_norm(q.data(), idx, k, y)) continue;
      if (y.dot(y) < best_v.dot(best_v)) {
        best_v = y;
        best_m = k;
        for (int i = 0; i < k; ++i) best[i] = idx[i];
      }
    }
    if (best_m == 0) break;  // no progress
    v = best_v;
    m = best_m;
    for (int i = 0; i < m; ++i) simplex[i] = best[i];
  }

  HullDistance d;
  const R len = sqrt_r(v.dot(v));
  d.upper = static_cast<double>(len);
  if (len > 0) {
    const V<R> u = (R(1) / len) * v;
    R lo = q[0].dot(u);
    for (int i = 1; i < n; ++i) lo = std::min(lo, q[i].dot(u));
    d.lower = static_cast<double>(std::max<R>(0, lo));
  }
  return d;
}

}  // namespace

HullDistance hull_distance(std::span<const Vec3> points, const Vec3& x) {
  const HullDistance d = hull_distance_in<long double>(points, x);
  double scale = 1.0 + x.norm();
  for (const Vec3& p : points) scale = std::max(scale, 1.0 + p.norm());
  if (d.upper - d.lower <= 1e-15 * scale) return d;
  // Nearly degenerate simplices (thin slivers): redo in quad precision.
  return hull_distance_in<__float128>(points, x);
}

double ssch_excess(SschView v, const Vec3& x) {
  const HullDistance d = hull_distance(v.points, x);
  double scale = 1.0 + x.norm();
  for (const Vec3& p : v.points) scale = std::max(scale, 1.0 + p.norm());
  if (d.upper - d.lower <= 1e-12 * scale) return d.upper - v.radius;
  return reference_point_hull_distance(v.points, x).distance - v.radius;
}

double ssch_excess_banded(SschView v, const Vec3& x, double band) {
  // d(x, hull) <= min_i |x − p_i|: a point that deep inside needs no exact query.
  double nearest = 1e300;
  for (const Vec3& p : v.points) nearest = std::min(nearest, (x - p).norm());
  if (nearest - v.radius <= -band) return nearest - v.radius;
  return ssch_excess(v, x);
}

void ContainmentStats::add(double excess, double scale) {
  ++samples;
  const double margin = -excess / scale;
  if (excess > tolerance * scale) ++violations;
  if (margin <= band) ++hits;
  worst_margin = std::min(worst_margin, margin);
  worst_excess_abs = std::max(worst_excess_abs, excess);
}

void ContainmentStats::check(SschView v, const Vec3& x, double scale) {
  add(ssch_excess_banded(v, x, band * scale), scale);
}

void ContainmentStats::merge(const ContainmentStats& o) {
  samples += o.samples;
  violations += o.violations;
  hits += o.hits;
  worst_margin = std::min(worst_margin, o.worst_margin);
  worst_excess_abs = std::max(worst_excess_abs, o.worst_excess_abs);
}

std::string ContainmentStats::summary(const std::string& label) const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%-34s %8lld samples, %lld outside, hit rate %6.2f%% (margin <= %.0e), worst "
                "margin %+.2e",
                label.c_str(), static_cast<long long>(samples), static_cast<long long>(violations),
                100.0 * hit_rate(), band, worst_margin);
  return buf;
}

SweepResult apply_checked(const JointOperation& op, const JointMotion& m, const Vec3& p) {
  const int cap = op.max_points();
  std::vector<Vec3> buf(cap + 4, Vec3::Constant(std::nan("")));
  const PointSweep s = op.apply(m, p, buf.data());
  EXPECT_GE(s.count, 1) << op.name();
  EXPECT_LE(s.count, cap) << op.name();
  for (int i = cap; i < cap + 4; ++i) EXPECT_TRUE(buf[i].hasNaN()) << op.name() << " wrote past max_points()";
  for (int i = 0; i < std::min(s.count, cap); ++i) EXPECT_TRUE(buf[i].allFinite()) << op.name();
  EXPECT_TRUE(std::isfinite(s.radius) && s.radius >= 0.0) << op.name();
  buf.resize(std::clamp(s.count, 0, cap));
  if (buf.empty()) buf.push_back(p);  // keep callers' views non-empty after a failure
  return {buf, s.radius};
}

double uniform_real(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

double log_uniform(std::mt19937_64& rng, double lo_exp, double hi_exp) {
  return std::pow(10.0, uniform_real(rng, lo_exp, hi_exp));
}

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    const double len = v.norm();
    if (len > 1e-6) return v / len;
  }
}

Vec3 random_direction_orthogonal(std::mt19937_64& rng, const Vec3& n) {
  for (;;) {
    const Vec3 v = random_direction(rng);
    const Vec3 w = v - v.dot(n) * n;
    if (w.norm() > 1e-3) return w.normalized();
  }
}

Mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Mat3 axis_angle(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

}  // namespace kinsweep::testing
