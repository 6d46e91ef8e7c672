// GJK distance between two convex sets given by support maps (private kernel).
// Algorithm, termination, lower bound and accuracy: docs/distance.md.
//
// Sources: Gilbert, Johnson, Keerthi (1988); van den Bergen, "A fast and robust GJK
// implementation for collision detection of convex objects" (1999) for the duality-gap
// termination; Montanari, Petrinic, Barbieri (2017) for the idea of solving each
// sub-simplex independently and keeping the best candidate instead of trusting one
// chain of sign tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/distance/support.hpp"

namespace kinsweep::gjk {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();
/// A triangle with sin(angle) below this, or a tetrahedron with det below this times
/// |e1||e2||e3|, is treated as flat: its orientation sign is rounding noise.
inline constexpr double kFlat = 64.0 * kEps;
/// |v| below this times the simplex size is the origin itself (overlap).
inline constexpr double kOverlap = 16.0 * kEps;
/// A tetrahedron is taken to contain the origin when its weights are positive and
/// reproduce the origin to this times the simplex size, |Σλy| <= kInside·max|y|: the
/// origin is then within that distance of the tetrahedron, so Overlap errs by no more.
inline constexpr double kInside = 1024.0 * kEps;

/// Closest point v of a simplex {y_0..y_{n-1}} to the origin, as barycentric weights
/// on the smallest sub-simplex that carries it.
struct Closest {
  Vec3 v;       ///< the closest point, Σ λ_m y_m
  Vec3 search;  ///< next search vector: v, or |v|·(face normal) when that is sharper
  double vv;    ///< |v|²
  double lambda[4];
  int index[4];  ///< into the input simplex
  int size;
};

inline void closest_vertex(const Vec3* y, int i, Closest& c) {
  c.v = y[i];
  c.search = c.v;
  c.vv = c.v.squaredNorm();
  c.lambda[0] = 1.0;
  c.index[0] = i;
  c.size = 1;
}

inline void closest_segment(const Vec3* y, int i, int j, Closest& c) {
  const Vec3 t = y[j] - y[i];
  const double num = -y[i].dot(t);  // projection of the origin, unnormalised
  const double tt = t.squaredNorm();
  if (num <= 0.0) return closest_vertex(y, i, c);
  if (num >= tt) return closest_vertex(y, j, c);
  const double s = num / tt;
  c.v = y[i] + s * t;
  c.search = c.v;
  c.vv = c.v.squaredNorm();
  c.lambda[0] = 1.0 - s;
  c.lambda[1] = s;
  c.index[0] = i;
  c.index[1] = j;
  c.size = 2;
}

inline void keep_better(const Closest& candidate, Closest& best) {
  if (candidate.vv < best.vv) best = candidate;
}

inline void closest_triangle(const Vec3* y, int i, int j, int k, Closest& c) {
  const Vec3 e1 = y[j] - y[i];
  const Vec3 e2 = y[k] - y[i];
  const Vec3 n = e1.cross(e2);
  const double nn = n.squaredNorm();
  // Edge opposite a vertex is a candidate iff that vertex's weight is <= 0 (the origin
  // projects outside across that edge); a flat triangle makes every edge a candidate.
  // Nothing is lost: the offset from the closest point x* to the projected origin lies in
  // the normal cone at x*, so some edge through x* has the origin strictly outside it.
  // The same holds for the faces of a tetrahedron.
  bool edge_jk = true, edge_ik = true, edge_ij = true;
  if (nn > kFlat * kFlat * e1.squaredNorm() * e2.squaredNorm()) {
    // Barycentric weights of the origin's projection onto the plane:
    // λ_j = n·(q×e2)/|n|², λ_k = n·(e1×q)/|n|², q = −y_i (the normal part drops out).
    const Vec3 q = -y[i];
    const double lj = q.dot(e2.cross(n)) / nn;
    const double lk = q.dot(n.cross(e1)) / nn;
    const double li = 1.0 - lj - lk;
    if (li > 0.0 && lj > 0.0 && lk > 0.0) {
      c.v = li * y[i] + lj * y[j] + lk * y[k];
      c.vv = c.v.squaredNorm();
      // Σλy is accurate to ~ε|y| in position, so its direction only to ~ε|y|/|v|: when
      // |v| << |y| (a flat set nearly through the origin) that tilt sends the next
      // support query astray. The normal, from the edges, has direction error
      // ~ε/sin(angle); search along it when that is the sharper of the two. Any unit
      // search direction u gives a valid lower bound u·w, so the gap stays a certificate.
      const double y2 = std::max({y[i].squaredNorm(), y[j].squaredNorm(), y[k].squaredNorm()});
      if (nn * y2 > c.vv * e1.squaredNorm() * e2.squaredNorm()) {
        const double side = n.dot(y[i]) >= 0.0 ? 1.0 : -1.0;
        c.search = n * (side * std::sqrt(c.vv / nn));
      } else {
        c.search = c.v;
      }
      c.lambda[0] = li;
      c.lambda[1] = lj;
      c.lambda[2] = lk;
      c.index[0] = i;
      c.index[1] = j;
      c.index[2] = k;
      c.size = 3;
      return;
    }
    edge_jk = li <= 0.0;
    edge_ik = lj <= 0.0;
    edge_ij = lk <= 0.0;
  }
  c.vv = std::numeric_limits<double>::infinity();
  Closest t;
  if (edge_ij) closest_segment(y, i, j, t), keep_better(t, c);
  if (edge_ik) closest_segment(y, i, k, t), keep_better(t, c);
  if (edge_jk) closest_segment(y, j, k, t), keep_better(t, c);
}

/// Returns true iff the origin is inside the tetrahedron y_0..y_3, by positive weights that
/// reproduce it (see kInside); otherwise the closest point on its faces.
inline bool closest_tetrahedron(const Vec3* y, Closest& c) {
  const Vec3 e1 = y[1] - y[0];
  const Vec3 e2 = y[2] - y[0];
  const Vec3 e3 = y[3] - y[0];
  const Vec3 c23 = e2.cross(e3);
  const Vec3 c31 = e3.cross(e1);
  const Vec3 c12 = e1.cross(e2);
  const double det = e1.dot(c23);
  bool face[4] = {true, true, true, true};  // face opposite vertex m
  if (det * det > kFlat * kFlat * e1.squaredNorm() * e2.squaredNorm() * e3.squaredNorm()) {
    // Cramer: origin = y_0 + Σ λ_m e_m, λ_m = (−y_0)·(cofactor)/det.
    const Vec3 q = -y[0];
    double l1 = q.dot(c23) / det;
    double l2 = q.dot(c31) / det;
    double l3 = q.dot(c12) / det;
    double l0 = 1.0 - l1 - l2 - l3;
    const double y2 =
        std::max({y[0].squaredNorm(), y[1].squaredNorm(), y[2].squaredNorm(), y[3].squaredNorm()});
    if (l0 > 0.0 && l1 > 0.0 && l2 > 0.0 && l3 > 0.0) {
      // On a thin tetrahedron the ratios carry errors ~ε/thickness: one step of
      // iterative refinement on the residual Σλy brings it back to rounding level, and
      // the residual then tells whether the weights are real. On a tetrahedron that is
      // flat up to rounding (a planar set with large coordinates) all four signs can
      // agree by accident; its residual stays large and every face is tried instead.
      const Vec3 residual = y[0] + l1 * e1 + l2 * e2 + l3 * e3;
      l1 -= residual.dot(c23) / det;
      l2 -= residual.dot(c31) / det;
      l3 -= residual.dot(c12) / det;
      l0 = 1.0 - l1 - l2 - l3;
    }
    const Vec3 origin = l0 * y[0] + l1 * y[1] + l2 * y[2] + l3 * y[3];
    if (l0 > 0.0 && l1 > 0.0 && l2 > 0.0 && l3 > 0.0 &&
        origin.squaredNorm() <= kInside * kInside * y2) {
      c.v.setZero();
      c.search.setZero();
      c.vv = 0.0;
      c.lambda[0] = l0;
      c.lambda[1] = l1;
      c.lambda[2] = l2;
      c.lambda[3] = l3;
      for (int m = 0; m < 4; ++m) c.index[m] = m;
      c.size = 4;
      return true;
    }
    if (l0 > 0.0 && l1 > 0.0 && l2 > 0.0 && l3 > 0.0) {
      // Inconsistent weights: treat as flat and try every face.
    } else {
      face[0] = l0 <= 0.0;
      face[1] = l1 <= 0.0;
      face[2] = l2 <= 0.0;
      face[3] = l3 <= 0.0;
    }
  }
  c.vv = std::numeric_limits<double>::infinity();
  Closest t;
  if (face[3]) closest_triangle(y, 0, 1, 2, t), keep_better(t, c);
  if (face[2]) closest_triangle(y, 0, 1, 3, t), keep_better(t, c);
  if (face[1]) closest_triangle(y, 0, 2, 3, t), keep_better(t, c);
  if (face[0]) closest_triangle(y, 1, 2, 3, t), keep_better(t, c);
  return false;
}

/// Closest point of conv{y_0..y_{n-1}} (n = 1..4) to the origin. True iff the origin is
/// strictly inside a non-flat tetrahedron.
inline bool closest_on_simplex(const Vec3* y, int n, Closest& c) {
  switch (n) {
    case 1:
      closest_vertex(y, 0, c);
      return false;
    case 2:
      closest_segment(y, 0, 1, c);
      return false;
    case 3:
      closest_triangle(y, 0, 1, 2, c);
      return false;
    default:
      return closest_tetrahedron(y, c);
  }
}

/// Result of the GJK kernel, radii not applied.
struct Output {
  DistanceStatus status = DistanceStatus::Converged;
  /// Best point p of A−B found has |p|² = vv; v is the search vector there (|v| = |p|,
  /// along p or along the face normal, see closest_triangle): −v̂ is the A→B direction.
  Vec3 v = Vec3::Zero();
  double vv = 0.0;
  /// max over iterations of v̂_k·w_k: lower bound on the core distance in exact
  /// arithmetic (−inf if no query was made).
  double lower_bound = -std::numeric_limits<double>::infinity();
  double max_w_l1 = 0.0;  ///< max_k ‖w_k‖₁, for the rounding margin of lower_bound
  /// Sum of the extents reported by SupportMapWithExtent maps (0 for others): bounds the
  /// rounding of the support scores, for the same margin.
  double score_extent = 0.0;
  Vec3 a = Vec3::Zero();  ///< point of A with a − b = v (the core witnesses)
  Vec3 b = Vec3::Zero();
  int iterations = 0;
};

template <SupportMap S>
Vec3 first_support(const S& shape, const Vec3& d, double& extent) {
  if constexpr (SupportMapWithExtent<S>) {
    double e = 0.0;
    const Vec3 p = shape.support(d, e);
    extent += e;
    return p;
  } else {
    return shape.support(d);
  }
}

/// GJK on A − B. `v_start` is the first search vector: the first support query is
/// w = s_A(−v_start) − s_B(v_start), so pass minus the expected A→B direction.
/// Stops on the duality gap |v|² − v·w <= rel·|v|² + abs·|v|, on a repeated support
/// point, on a non-decreasing |v| (no progress; the previous, better simplex is kept),
/// on overlap, or after options.max_iterations support queries.
template <SupportMap SA, SupportMap SB>
Output closest_points(const SA& A, const SB& B, const Vec3& v_start,
                      const DistanceOptions& options) {
  struct Vertex {
    Vec3 w, a, b;
  };
  Vertex vertex[4];
  int slot[4] = {0, 1, 2, 3};  // slot[0..size) hold the simplex, oldest first
  double lambda[4] = {0.0, 0.0, 0.0, 0.0};
  int size = 0;

  Output out;
  Vec3 v = v_start;
  double vv = std::numeric_limits<double>::infinity();
  const int max_iterations = std::max(1, options.max_iterations);
  out.status = DistanceStatus::IterationLimit;

  while (out.iterations < max_iterations) {
    ++out.iterations;
    Vec3 p_a, p_b;
    if (out.iterations == 1) {  // the first pass over the points also measures them
      p_a = first_support(A, Vec3(-v), out.score_extent);
      p_b = first_support(B, v, out.score_extent);
    } else {
      p_a = A.support(-v);
      p_b = B.support(v);
    }
    const Vec3 w = p_a - p_b;
    const double vw = v.dot(w);
    const double v_norm = std::sqrt(v.squaredNorm());
    // Every x in A−B has v·x >= v·w, so |x| >= v̂·w.
    out.lower_bound = std::max(out.lower_bound, vw / v_norm);
    out.max_w_l1 = std::max(out.max_w_l1, w.lpNorm<1>());

    if (size > 0) {
      if (vv - vw <= options.relative_tolerance * vv + options.absolute_tolerance * v_norm) {
        out.status = DistanceStatus::Converged;
        break;
      }
      bool repeated = false;
      for (int m = 0; m < size; ++m) repeated |= (vertex[slot[m]].w == w);
      if (repeated) {  // w is already in the simplex: no further progress possible
        out.status = DistanceStatus::Converged;
        break;
      }
    }

    // The free slot (size <= 3 here) receives w; the old simplex stays intact in case
    // the new one turns out no better.
    const int fresh = slot[size];
    vertex[fresh] = {w, p_a, p_b};
    const int n = size + 1;
    Vec3 y[4];
    double y_max2 = 0.0;
    for (int m = 0; m < n; ++m) {
      y[m] = vertex[slot[m]].w;
      y_max2 = std::max(y_max2, y[m].squaredNorm());
    }
    Closest c;
    const bool inside = closest_on_simplex(y, n, c);
    if (!inside && size > 0 && !(c.vv < vv)) {
      out.status = DistanceStatus::Converged;  // no progress: keep the previous simplex
      break;
    }

    int new_slot[4];
    int used = 0;
    for (int m = 0; m < c.size; ++m) {
      new_slot[m] = slot[c.index[m]];
      lambda[m] = c.lambda[m];
      used |= 1 << new_slot[m];
    }
    int s = c.size;
    for (int m = 0; m < 4; ++m)  // keep the unused slots after the used ones
      if (!(used & (1 << m))) new_slot[s++] = m;
    for (int m = 0; m < 4; ++m) slot[m] = new_slot[m];
    size = c.size;
    v = c.search;
    vv = c.vv;

    if (inside || vv <= kOverlap * kOverlap * y_max2 ||
        vv <= options.absolute_tolerance * options.absolute_tolerance) {
      out.status = DistanceStatus::Overlap;
      break;
    }
  }

  out.v = v;
  out.vv = size > 0 ? vv : 0.0;
  for (int m = 0; m < size; ++m) {
    out.a += lambda[m] * vertex[slot[m]].a;
    out.b += lambda[m] * vertex[slot[m]].b;
  }
  return out;
}

}  // namespace kinsweep::gjk
