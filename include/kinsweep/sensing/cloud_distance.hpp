// Distance from a swept volume (an SSCH) to a sensed obstacle cloud: the smallest SSCH
// distance to any cell ball, found by branch and bound over the cloud's hierarchy.
// Certified: the result never exceeds the true distance to the point balls; exact to
// the cell balls unless a limit cut it short (then a lower bound, and says so).
// Proof: docs/sensing.md.
#pragma once

#include <limits>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/sensing/obstacle_cloud.hpp"

namespace kinsweep {

struct CloudQueryOptions {
  /// Growth of every cell ball [m], >= 0: moving obstacles (v·(age + T_stop)) and the
  /// capture pose's uncertainty.
  double inflation = 0.0;
  /// Once the distance is certified above this [m], stop with that lower bound (the
  /// verdict needs no more). Infinity: always the exact distance to the cell balls.
  double stop_above = std::numeric_limits<double>::infinity();
  /// Once a cell at or below this distance is found [m], stop: a verdict needs no more
  /// (the body is within it). The result is then the certified lower bound
  /// min(found, bounds of what is left), flagged inexact when a bound left is smaller.
  /// −∞ (the default) or NaN: never.
  double stop_at_or_below = -std::numeric_limits<double>::infinity();
  /// Most exact SSCH-to-cell-ball distances per query; -1: no limit. Past it, the
  /// result is the certified lower bound of the nodes left (bounded cost).
  int max_exact = -1;
  /// Tolerance [m], >= 0 (NaN or negative: 0). 0: exact to the cell balls. Above 0, a
  /// node or cell whose bound is within this of the best value found is not examined:
  /// the result is then the smallest such bound (a certified lower bound at most this
  /// below the exact distance to the cell balls) with exact = false, unless nothing
  /// left could beat the best value. Far bodies facing a wide surface get cheap.
  double exact_within = 0.0;
};

struct CloudDistance {
  /// Certified lower bound of the distance between the body and every point ball
  /// (grown by the inflation); exact to the cell balls when `exact`.
  double distance = std::numeric_limits<double>::infinity();
  bool exact = true;   ///< false: only a lower bound (stop_above, max_exact or exact_within)
  int cell = -1;       ///< nearest cell found, -1 for none (empty cloud or not reached)
  Vec3 witness_body = Vec3::Zero();   ///< closest points, in the cloud's frame
  Vec3 witness_cloud = Vec3::Zero();
  int cells_checked = 0;  ///< exact SSCH-to-ball distances computed
  int nodes_visited = 0;
};

/// Traversal scratch sized once at set-up (no allocation in the cycle).
class CloudQueryScratch {
 public:
  /// For clouds whose depth() is at most `max_depth`.
  explicit CloudQueryScratch(int max_depth = 64);
  int max_depth() const { return max_depth_; }

 private:
  friend CloudDistance cloud_distance(SschView, const ObstacleCloud&, const CloudQueryOptions&, CloudQueryScratch&);
  int max_depth_;
  std::vector<int> stack_;
  std::vector<double> stack_bound_;
};

/// Distance from `body` (in the cloud's frame) to `cloud`. Never allocates, never
/// throws; a cloud deeper than the scratch allows gives a lower bound of 0 (STOP), not
/// a wrong answer. An empty cloud gives infinity, exact.
CloudDistance cloud_distance(SschView body, const ObstacleCloud& cloud, const CloudQueryOptions& options,
                             CloudQueryScratch& scratch);

/// Brute force over every cell ball: the reference the tests compare with.
CloudDistance cloud_distance_reference(SschView body, const ObstacleCloud& cloud, double inflation = 0.0);

}  // namespace kinsweep
