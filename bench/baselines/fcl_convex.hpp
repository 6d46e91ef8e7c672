// Internal to the FCL baselines (built only with FCL): a point set as the fcl::Convex
// of its hull, as FclSschDistance builds it (qhull faces, degenerate sets handled).
#pragma once

#include <memory>
#include <span>

#include <fcl/geometry/shape/convex.h>

#include "kinsweep/core/types.hpp"

namespace kinsweep::bench {

/// Throws std::runtime_error when no hull can be built.
std::shared_ptr<fcl::Convex<double>> fcl_hull_convex(std::span<const Vec3> points);

}  // namespace kinsweep::bench
