// Synthetic depth frames by exact SSCH ray casts, with the truth of every pixel.
#include "kinsweep/viz/depth_render.hpp"

#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/viz/frame_poses.hpp"
#include "kinsweep/viz/raycast.hpp"

namespace kinsweep::viz {
namespace {

bool has_distortion(const Intrinsics& in) {
  for (double k : in.distortion)
    if (k != 0.0) return true;
  return false;
}

/// Normalised image coordinates (x/z, y/z) of every pixel centre, row by row: one batched
/// undistortion instead of one cv call per pixel.
std::vector<cv::Point2d> normalised_pixels(const Intrinsics& in) {
  std::vector<cv::Point2d> px;
  px.reserve(static_cast<std::size_t>(in.width) * static_cast<std::size_t>(in.height));
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) px.emplace_back(u, v);
  if (!has_distortion(in)) {
    for (cv::Point2d& p : px) p = {(p.x - in.cx) / in.fx, (p.y - in.cy) / in.fy};
    return px;
  }
  const cv::Mat K = (cv::Mat_<double>(3, 3) << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
  const cv::Mat d(1, 5, CV_64F, const_cast<double*>(in.distortion.data()));
  std::vector<cv::Point2d> out;
  // As pixel_ray: the default 5 iterations leave ~0.1 px at strong distortion.
  cv::undistortPoints(px, out, K, d, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  return out;
}

}  // namespace

DepthRender render_depth(const Intrinsics& in, const Isometry& X_camera_root, std::span<const Ssch> volumes_root,
                         const DepthRenderOptions& options) {
  validate(in, "render_depth: intrinsics");
  require(options.max_depth > 0 && options.tolerance > 0, "render_depth: max_depth and tolerance must be > 0");
  DepthRender out;
  out.depth = cv::Mat(in.height, in.width, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  out.label = cv::Mat(in.height, in.width, CV_32SC1, cv::Scalar(-1));
  const Isometry X_root_camera = X_camera_root.inverse();
  const std::vector<cv::Point2d> xy = normalised_pixels(in);
  for (int v = 0; v < in.height; ++v) {
    for (int u = 0; u < in.width; ++u) {
      const cv::Point2d& n = xy[static_cast<std::size_t>(v) * in.width + u];
      const Vec3 d_camera = Vec3(n.x, n.y, 1.0).normalized();
      const Ray ray{X_root_camera.translation(), X_root_camera.linear() * d_camera};
      // z = t·d_z: the farthest t worth tracing is max_depth / d_z.
      const RayHit hit = raycast(ray, volumes_root, options.max_depth / d_camera.z(), options.tolerance);
      if (!hit.hit) continue;
      out.depth.at<float>(v, u) = static_cast<float>(hit.distance * d_camera.z());
      out.label.at<int>(v, u) = hit.object;
    }
  }
  return out;
}

DepthRender render_depth(const Model& model, const State& state, const Intrinsics& in, const Isometry& X_camera_root,
                         std::span<const Ssch> obstacles_root, const DepthRenderOptions& options) {
  const std::vector<Isometry> X_root_frame = frame_poses(model, state);
  std::vector<Ssch> volumes;
  volumes.reserve(model.bodies().size() + obstacles_root.size());
  for (const Body& body : model.bodies())
    volumes.push_back(transformed(X_root_frame[static_cast<std::size_t>(body.frame)], body.shape));
  volumes.insert(volumes.end(), obstacles_root.begin(), obstacles_root.end());
  return render_depth(in, X_camera_root, volumes, options);
}

cv::Mat to_depth16(const cv::Mat& depth, double depth_scale) {
  require(depth.type() == CV_32FC1, "to_depth16: expected a CV_32FC1 depth image");
  require(depth_scale > 0 && std::isfinite(depth_scale), "to_depth16: depth_scale must be > 0");
  cv::Mat out(depth.size(), CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const double z = depth.at<float>(v, u);
      if (!std::isfinite(z) || z <= 0) continue;
      const double units = std::round(z / depth_scale);
      if (units >= 1 && units <= 65535) out.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(units);
    }
  return out;
}

std::vector<Vec3> back_project(const cv::Mat& depth, const Intrinsics& in, double depth_scale) {
  validate(in, "back_project: intrinsics");
  require(depth.type() == CV_32FC1 || depth.type() == CV_16UC1, "back_project: expected CV_32FC1 or CV_16UC1");
  require(depth.cols == in.width && depth.rows == in.height, "back_project: image size differs from the intrinsics");
  const std::vector<cv::Point2d> xy = normalised_pixels(in);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec3> points(xy.size(), Vec3(nan, nan, nan));
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const double z = depth.type() == CV_32FC1 ? depth.at<float>(v, u) : depth.at<std::uint16_t>(v, u) * depth_scale;
      if (!std::isfinite(z) || z <= 0) continue;
      const std::size_t i = static_cast<std::size_t>(v) * in.width + u;
      points[i] = z * Vec3(xy[i].x, xy[i].y, 1.0);
    }
  return points;
}

Ssch box_volume(const Vec3& centre, const Vec3& h) {
  Ssch box;
  for (int k = 0; k < 8; ++k)
    box.points.push_back(centre + Vec3((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z()));
  return box;
}

}  // namespace kinsweep::viz
