// What is removed from a sensed cloud before it becomes an obstacle set, and counted:
// non-finite entries, points outside a region of interest, the ground, and the robot's
// own points. Each filter but the first is off by default; what a filter drops is not
// checked, so each is documented with its risk (docs/sensing.md#filters).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep {

/// An oriented box: points p with |X_box_cloud · p| <= half_extents componentwise.
struct RegionBox {
  Isometry X_cloud_box = Isometry::Identity();  ///< the box's pose in the cloud's frame
  Vec3 half_extents = Vec3::Zero();
};

/// The ground: points with normal·p - offset <= height are dropped (the plane
/// normal·p = offset, normal a unit vector pointing up, all in the cloud's frame).
struct GroundFilter {
  Vec3 normal = Vec3::UnitZ();
  double offset = 0.0;
  double height = 0.02;
};

struct CloudFilter {
  std::optional<RegionBox> region;   ///< keep only points inside
  std::optional<GroundFilter> ground;
  /// The robot's bodies at the capture configuration, in the cloud's frame: a point
  /// whose distance to one of them is at most self_padding is the robot's own and is
  /// removed; a point farther from every body than self_padding is never removed.
  std::span<const Ssch> self_bodies;
  double self_padding = 0.02;
};

struct CloudFilterStats {
  std::size_t points_in = 0;
  std::size_t non_finite = 0;
  std::size_t outside_region = 0;
  std::size_t ground = 0;
  std::size_t self_filtered = 0;
  std::size_t points_used = 0;
  /// The farthest finite input point from the input frame's origin (rounded up): with
  /// X_cloud_in the sensor's pose, the range that the sensor's orientation error scales.
  double input_range = 0.0;
};

/// Writes the points of `in` that pass every filter to `out` (cleared first; reuses
/// its capacity), in order. Throws Error for a filter that is not finite or a padding
/// < 0. O(n + points near the bodies): points are bucketed before the exact test.
CloudFilterStats filter_cloud(std::span<const Vec3> in, const CloudFilter& filter, std::vector<Vec3>& out);

/// The same for points given in another frame: `out` holds X_cloud_in · p for every kept
/// p of `in`, transformed in the same pass (one pass over a frame instead of two).
/// Throws Error for a transform that is not finite.
CloudFilterStats filter_cloud(std::span<const Vec3> in, const Isometry& X_cloud_in, const CloudFilter& filter,
                              std::vector<Vec3>& out);

}  // namespace kinsweep
