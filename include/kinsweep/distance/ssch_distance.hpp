// Exact distance between two SSCHs: GJK on support functions, no hull is built.
// Derivation, termination and accuracy: docs/distance.md.
#pragma once

#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep {

enum class DistanceStatus {
  Converged,      ///< distance exact to DistanceOptions::relative_tolerance
  Overlap,        ///< the hulls intersect: distance 0
  IterationLimit,  ///< stopped early: `distance` is only the certified lower bound
  LowerBoundOnly   ///< not refined this cycle (time budget): `distance` is a certified lower bound
};

/// True when DistanceResult::distance is the exact distance, false when it is only a
/// certified lower bound.
inline bool is_exact(DistanceStatus s) {
  return s == DistanceStatus::Converged || s == DistanceStatus::Overlap;
}

struct DistanceOptions {
  /// Stop when the duality gap |v| - v·w/|v| <= relative_tolerance·|v| (+ abs floor).
  double relative_tolerance = 1e-12;
  double absolute_tolerance = 1e-15;
  int max_iterations = 128;
};

/// Warm start: the last separating direction of the pair (any nonzero vector, or
/// zero for none). Updated by ssch_distance.
struct DistanceCache {
  Vec3 direction = Vec3::Zero();
};

/// Result of a distance query. All points in the frame both SSCHs are given in.
struct DistanceResult {
  DistanceStatus status = DistanceStatus::Converged;
  /// SSCH distance max(0, core_distance - r_a - r_b). Exact when Converged or
  /// Overlap; otherwise equals lower_bound (a certified lower bound).
  double distance = 0.0;
  /// Distance between the two convex hulls (radii not subtracted).
  double core_distance = 0.0;
  /// Certified lower bound on `distance`, whatever the status.
  double lower_bound = 0.0;
  /// Closest points of the two SSCHs (on the hulls when they overlap).
  Vec3 witness_a = Vec3::Zero();
  Vec3 witness_b = Vec3::Zero();
  /// Unit separating direction from A towards B; zero when the hulls overlap.
  Vec3 direction = Vec3::Zero();
  int iterations = 0;
};

/// Distance between SSCH a and SSCH b (both non-empty, same frame). Never allocates.
DistanceResult ssch_distance(SschView a, SschView b, const DistanceOptions& options = {},
                             DistanceCache* cache = nullptr);

}  // namespace kinsweep
