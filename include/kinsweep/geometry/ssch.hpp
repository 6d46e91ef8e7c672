// Sphere-swept convex hull (SSCH), eq. (1) of the paper:
//   V(r; p_1..p_n) = conv{p_1..p_n} ⊕ {b : |b| <= r}.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

/// Non-owning view of an SSCH: points plus radius, in a frame the owner names.
/// The view is what distance queries and joint sweeps read; it never allocates.
struct SschView {
  std::span<const Vec3> points;
  double radius = 0.0;
};

/// Owning SSCH, used for the static body shapes of a model (set-up time only).
struct Ssch {
  std::vector<Vec3> points;
  double radius = 0.0;

  SschView view() const { return {points, radius}; }
};

/// The same SSCH mapped by a rigid transform X_A_B (points in B to points in A).
inline Ssch transformed(const Isometry& X_A_B, const Ssch& s_B) {
  Ssch s_A;
  s_A.radius = s_B.radius;
  s_A.points.reserve(s_B.points.size());
  for (const Vec3& p : s_B.points) s_A.points.push_back(X_A_B * p);
  return s_A;
}

}  // namespace kinsweep
