// Synthetic depth images with known truth per pixel: the model's bodies at a configuration
// and known obstacles, seen by a depth camera. For testing what consumes depth frames (the
// self filter, cloud snapshots) against geometry whose every pixel is labelled.
#pragma once

#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/viz/camera.hpp"

namespace kinsweep::viz {

struct DepthRenderOptions {
  /// Readings beyond this [m, along the optical axis] are "no reading".
  double max_depth = 10.0;
  /// Sphere-tracing tolerance [m]: every hit lies within it of the exact SSCH surface.
  double tolerance = 1e-6;
};

/// A depth frame and what every pixel saw.
struct DepthRender {
  /// CV_32FC1, depth along the optical axis (z_camera) [m]; NaN where no surface was hit.
  cv::Mat depth;
  /// CV_32SC1: index into the volumes the image was rendered from, -1 where none was hit.
  cv::Mat label;
};

/// Depth image of SSCHs (root frame; boxes are 8 corners with radius 0, spheres one point)
/// seen by a camera at X_camera_root: per pixel centre, the first exact SSCH surface hit
/// along the pixel's ray (viz::raycast sphere tracing; lens distortion through pixel_ray).
/// Allocates; for tests and tools, not for the cycle. Throws Error for invalid intrinsics.
DepthRender render_depth(const Intrinsics& intrinsics, const Isometry& X_camera_root,
                         std::span<const Ssch> volumes_root, const DepthRenderOptions& options = {});

/// The model's bodies at configuration_of(state) (frame_poses) followed by `obstacles_root`:
/// label b < bodies().size() is body b, label bodies().size() + k is obstacle k.
DepthRender render_depth(const Model& model, const State& state, const Intrinsics& intrinsics,
                         const Isometry& X_camera_root, std::span<const Ssch> obstacles_root,
                         const DepthRenderOptions& options = {});

/// The 16-bit image a depth camera writes: round(depth / depth_scale), 0 for no reading
/// (NaN, or beyond 65535 units). Quantisation moves a reading by at most depth_scale / 2.
cv::Mat to_depth16(const cv::Mat& depth, double depth_scale = 0.001);

/// Camera-frame points of a depth image (CV_32FC1 in metres or CV_16UC1 times depth_scale),
/// organised row by row, NaN where there is no reading: z · K⁻¹ (u, v, 1) of the undistorted
/// pixel (the inverse of render_depth for any lens).
std::vector<Vec3> back_project(const cv::Mat& depth, const Intrinsics& intrinsics, double depth_scale = 0.001);

/// An axis-aligned box as an SSCH (8 corners, radius 0), in the frame of `centre`.
Ssch box_volume(const Vec3& centre, const Vec3& half_extents);

}  // namespace kinsweep::viz
