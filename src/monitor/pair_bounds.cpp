#include "pair_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kinsweep {

double sphere_lower_bound(const BoundingSphere& sa, const BoundingSphere& sb) {
  const double lb = (sb.center - sa.center).norm() - sa.radius - sb.radius;
  return lb > 0.0 ? lb : 0.0;  // NaN (non-finite volumes) becomes 0: refine, or stop
}

// The boxes are padded for rounding; the sum of squares rounds by a few ulps, taken off.
double box_lower_bound(const BoundingBox& a, const BoundingBox& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({0.0, b.lo[i] - a.hi[i], a.lo[i] - b.hi[i]});
    sum += gap * gap;
  }
  const double lb = std::sqrt(sum) * (1.0 - 1e-12);
  return lb > 0.0 ? lb : 0.0;  // NaN becomes 0
}

bool piece_distance(std::span<const Workspace::LiftedPiece> pieces, SschView moving, const BoundingSphere& sphere,
                    const BoundingBox& box, bool pieces_a, double beat, DistanceResult& out, int& runs) {
  if (pieces.empty()) return false;
  double least = std::numeric_limits<double>::infinity();
  for (const Workspace::LiftedPiece& piece : pieces) {
    // A piece whose O(1) bound is already above the least found cannot lower it.
    if (std::max(sphere_lower_bound(piece.bounds, sphere), box_lower_bound(piece.box, box)) >= least) continue;
    const DistanceResult d = pieces_a ? ssch_distance(piece.volume, moving, DistanceOptions{}, nullptr)
                                      : ssch_distance(moving, piece.volume, DistanceOptions{}, nullptr);
    ++runs;
    if (!(d.lower_bound > beat)) return false;  // NaN too
    if (d.lower_bound < least) least = d.lower_bound, out = d;
  }
  return true;
}

}  // namespace kinsweep
