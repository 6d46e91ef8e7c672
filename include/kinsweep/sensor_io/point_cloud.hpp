// A point cloud as a reader returns it: points in the sensor's frame (metres; OpenCV
// optical axes for cameras: z forward, x right, y down), with NaN kept where an
// organised cloud has no reading, so width·height == points.size() when organised.
#pragma once

#include <cstddef>
#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

struct PointCloud {
  std::vector<Vec3> points;
  std::size_t width = 0;   ///< organised clouds: columns; unorganised: points.size()
  std::size_t height = 1;  ///< organised clouds: rows; unorganised: 1
  bool organised() const { return height > 1; }
};

}  // namespace kinsweep
