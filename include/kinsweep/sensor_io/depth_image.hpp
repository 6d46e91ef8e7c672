// Depth images back-projected into points of the camera's optical frame: 16-bit PNG
// or TIFF with a depth scale, or 32-bit float TIFF in metres, through the intrinsics
// and distortion of a camera file (the format `kinsweep calibrate` writes).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/sensor_io/point_cloud.hpp"

namespace kinsweep {

/// Pinhole intrinsics with OpenCV's distortion model (k1 k2 p1 p2 [k3 ...]).
struct DepthIntrinsics {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::vector<double> distortion;  ///< empty: none
};

struct DepthOptions {
  double depth_scale = 0.001;  ///< metres per unit of a 16-bit image (ignored for float)
  double min_depth = 0.0;      ///< readings at or below are "no reading" [m]
  double max_depth = 1e9;      ///< readings above are "no reading" [m]
};

/// Unknown space (off by default): pixels without a reading, and the space their
/// rays cross inside `region` (a box in the camera's frame), become occupied points,
/// sampled densely enough that every point of that space lies within `spacing`·√3/2
/// of a sample (docs/sensor-input.md#unknown-space). Samples are the centres of the
/// cells of edge `spacing`, anchored at `lo`, that meet such a frustum; deduplicated.
struct UnknownSpace {
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();  ///< axis-aligned box in the camera frame
  double spacing = 0.02;
};

/// An organised cloud (width × height, NaN where no reading) in the camera's optical
/// frame. Error naming the file for an unreadable image, a format other than PNG, TIFF,
/// PGM or PFM, a type other than 16-bit unsigned or 32-bit float, one channel, or a size
/// that differs from the intrinsics (checked from the header, before decoding).
/// A point is z·(x', y', 1) with z the depth along the optical axis and (x', y') the
/// pixel's undistorted normalised coordinates (cv::undistortPoints, once per pixel).
PointCloud read_depth_image(const std::string& path, const DepthIntrinsics& intrinsics, const DepthOptions& options = {});

/// The points of `unknown` appended for every pixel of `depth` that has no reading
/// (NaN). `depth` must be the organised cloud read_depth_image returned.
void add_unknown_space(const PointCloud& depth, const DepthIntrinsics& intrinsics, const UnknownSpace& unknown,
                       std::vector<Vec3>& out);

}  // namespace kinsweep
