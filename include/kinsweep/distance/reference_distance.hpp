// Independent exact reference distances, for validation and tests (not real time).
// Wolfe's minimum-norm-point algorithm on explicit point sets, in long double: it
// shares no code with the GJK of ssch_distance.hpp.
#pragma once

#include <span>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

struct ReferenceResult {
  double distance = 0.0;  ///< distance between conv(a) and conv(b) (or x and conv(a))
  Vec3 closest_a = Vec3::Zero();
  Vec3 closest_b = Vec3::Zero();
};

/// Exact Euclidean distance from point x to conv(points). points non-empty.
ReferenceResult reference_point_hull_distance(std::span<const Vec3> points, const Vec3& x);

/// Exact distance between conv(a) and conv(b): the minimum-norm point of the
/// explicit Minkowski difference {a_i - b_j}. O(|a|·|b|) memory.
ReferenceResult reference_hull_distance(std::span<const Vec3> a, std::span<const Vec3> b);

}  // namespace kinsweep
