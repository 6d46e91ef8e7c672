// Pinhole camera with OpenCV lens distortion: projecting root-frame points to pixels and
// casting a pixel back to a root-frame ray.
#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinsweep/core/types.hpp"

namespace kinsweep::viz {

/// Pinhole intrinsics in pixels, OpenCV convention (pixel (0,0) is the centre of the top-left
/// pixel). `distortion` is OpenCV's k1 k2 p1 p2 k3 (all zero: ideal pinhole).
struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  std::array<double, 5> distortion{};
};

/// A camera. Frames are OpenCV's: x right, y down, z forward (along the optical axis).
/// If `attached_frame` is empty the camera is fixed in the root frame and `X_camera_root` is its
/// pose; otherwise the camera moves with that link and its root pose is
/// X_camera_frame * X_frame_root(q), with X_frame_root from forward kinematics.
struct Camera {
  Intrinsics intrinsics;
  Isometry X_camera_root = Isometry::Identity();
  std::string attached_frame;
  Isometry X_camera_frame = Isometry::Identity();
};

/// Throws kinsweep::Error naming `what` unless fx, fy > 0, width, height > 0 and every value is
/// finite.
void validate(const Intrinsics& intrinsics, const std::string& what);

/// The 3x3 camera matrix K.
Eigen::Matrix3d camera_matrix(const Intrinsics& intrinsics);

/// Pixels of root-frame points, with lens distortion (as cv::projectPoints). Points at or behind
/// the camera plane (z_camera <= 0) get NaN pixels.
std::vector<Eigen::Vector2d> project(const Intrinsics& intrinsics, const Isometry& X_camera_root,
                                     std::span<const Vec3> p_root);

/// X_camera_root of a camera at `eye_root` looking at `target_root`, image up along `up_root`
/// (x right, y down, z forward). Throws Error when eye == target or up is along the view.
Isometry look_at(const Vec3& eye_root, const Vec3& target_root, const Vec3& up_root = Vec3::UnitZ());

/// A ray in the root frame: the camera centre and a unit direction.
struct Ray {
  Vec3 origin_root;
  Vec3 direction_root;
};

/// The ray through a (distorted) pixel: the pixel is undistorted first (cv::undistortPoints),
/// so project(point on the ray) returns the pixel again.
Ray pixel_ray(const Intrinsics& intrinsics, const Isometry& X_camera_root,
              const Eigen::Vector2d& pixel);

}  // namespace kinsweep::viz
