// Closest points of the small features that hold two hulls' witnesses: a point, a
// segment, a triangle (Ericson, Real-Time Collision Detection 5.1). Shared by the static
// and the swept distance Jacobians.
#pragma once

#include <algorithm>

#include "kinsweep/core/types.hpp"

namespace kinsweep::detail {

/// t ∈ [0, 1] of the point s0 + t·(s1 − s0) nearest to x.
inline double segment_parameter(const Vec3& x, const Vec3& s0, const Vec3& s1) {
  const Vec3 e = s1 - s0;
  return std::clamp((x - s0).dot(e) / e.squaredNorm(), 0.0, 1.0);
}

/// The parameters s, t of the closest points a0 + s·(a1 − a0), b0 + t·(b1 − b0) of two
/// segments; false when they are parallel (|sin| below 1e-9), where they are not unique.
inline bool segment_segment_parameters(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, double& s,
                                       double& t) {
  const Vec3 d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double aa = d1.squaredNorm(), ee = d2.squaredNorm(), f = d2.dot(r), c = d1.dot(r), bb = d1.dot(d2);
  const double denom = aa * ee - bb * bb;
  if (denom <= 1e-18 * aa * ee) return false;
  s = std::clamp((bb * f - c * ee) / denom, 0.0, 1.0);
  t = (bb * s + f) / ee;
  if (t < 0.0) t = 0.0, s = std::clamp(-c / aa, 0.0, 1.0);
  else if (t > 1.0) t = 1.0, s = std::clamp((bb - c) / aa, 0.0, 1.0);
  return true;
}

/// Barycentric weights w of x's projection onto the plane of triangle (t0, t1, t2);
/// false for a degenerate triangle or a projection outside it (beyond 1e-9).
inline bool triangle_weights(const Vec3& x, const Vec3& t0, const Vec3& t1, const Vec3& t2, double w[3]) {
  const Vec3 e1 = t1 - t0, e2 = t2 - t0, r = x - t0;
  const double a = e1.dot(e1), b = e1.dot(e2), c = e2.dot(e2), d = r.dot(e1), e = r.dot(e2);
  const double det = a * c - b * b;
  if (!(det > 1e-18 * a * c)) return false;
  const double u = (c * d - b * e) / det, v = (a * e - b * d) / det;
  w[0] = 1.0 - u - v, w[1] = u, w[2] = v;
  return w[0] >= -1e-9 && u >= -1e-9 && v >= -1e-9;
}

}  // namespace kinsweep::detail
