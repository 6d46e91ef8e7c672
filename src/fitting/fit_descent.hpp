// Volume descent of fit_ssch (internal): SSCH candidates from shape families laid in the
// hull's principal frames, then compass search over the points, the radius of every
// candidate being the exact r(P) = max_h d(h, conv P). docs/fitting.md, "Volume descent".
#pragma once

#include <span>
#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep::detail {

struct DescentResult {
  std::vector<Vec3> points;
  double radius = 0.0;  ///< r(points) over the hull vertices given, no margin
  double volume = 0.0;  ///< exact vol(conv points ⊕ B_radius)
};

/// The least-volume SSCH of at most n points found from the family seeds and from
/// `seeds` (each of at most n points), containing every point of `hull`.
/// `evaluations` counts the candidates measured.
DescentResult descend_volume(std::span<const Vec3> hull, std::size_t n, std::span<const std::vector<Vec3>> seeds,
                             int* evaluations);

}  // namespace kinsweep::detail
