#include "kinsweep/viz/camera.hpp"

#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "kinsweep/core/error.hpp"

namespace kinsweep::viz {
namespace {

cv::Mat cv_camera_matrix(const Intrinsics& in) {
  return (cv::Mat_<double>(3, 3) << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1);
}

cv::Mat cv_distortion(const Intrinsics& in) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = in.distortion[static_cast<std::size_t>(i)];
  return d;
}

}  // namespace

void validate(const Intrinsics& in, const std::string& what) {
  auto finite = [&](double v, const char* name) {
    require(std::isfinite(v), what + ": " + name + " is NaN or infinite");
  };
  finite(in.fx, "fx");
  finite(in.fy, "fy");
  finite(in.cx, "cx");
  finite(in.cy, "cy");
  require(in.fx > 0, what + ": fx must be > 0, got " + std::to_string(in.fx));
  require(in.fy > 0, what + ": fy must be > 0, got " + std::to_string(in.fy));
  require(in.width > 0, what + ": width must be > 0, got " + std::to_string(in.width));
  require(in.height > 0, what + ": height must be > 0, got " + std::to_string(in.height));
  for (std::size_t i = 0; i < in.distortion.size(); ++i)
    require(std::isfinite(in.distortion[i]), what + ": distortion[" + std::to_string(i) + "] is NaN or infinite");
}

Eigen::Matrix3d camera_matrix(const Intrinsics& in) {
  Eigen::Matrix3d K;
  K << in.fx, 0, in.cx, 0, in.fy, in.cy, 0, 0, 1;
  return K;
}

std::vector<Eigen::Vector2d> project(const Intrinsics& in, const Isometry& X_camera_root,
                                     std::span<const Vec3> p_root) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<Eigen::Vector2d> pixels(p_root.size(), Eigen::Vector2d(nan, nan));
  std::vector<cv::Point3d> p_camera;
  std::vector<std::size_t> index;
  p_camera.reserve(p_root.size());
  for (std::size_t i = 0; i < p_root.size(); ++i) {
    const Vec3 p = X_camera_root * p_root[i];
    // cv::projectPoints divides by z whatever its sign: a point behind the camera would land
    // on a valid-looking pixel.
    if (!(p.z() > 0) || !p.allFinite()) continue;
    p_camera.emplace_back(p.x(), p.y(), p.z());
    index.push_back(i);
  }
  if (p_camera.empty()) return pixels;
  std::vector<cv::Point2d> uv;
  const cv::Mat zero = cv::Mat::zeros(3, 1, CV_64F);
  cv::projectPoints(p_camera, zero, zero, cv_camera_matrix(in), cv_distortion(in), uv);
  for (std::size_t k = 0; k < index.size(); ++k) pixels[index[k]] = {uv[k].x, uv[k].y};
  return pixels;
}

Isometry look_at(const Vec3& eye, const Vec3& target, const Vec3& up) {
  require(eye.allFinite() && target.allFinite() && up.allFinite(), "look_at: NaN or infinite input");
  const Vec3 view = target - eye;
  require(view.norm() > 0, "look_at: eye and target coincide");
  const Vec3 z = view.normalized();
  const Vec3 side = z.cross(up);
  require(side.norm() > 1e-9 * up.norm() && up.norm() > 0, "look_at: up is parallel to the view direction");
  Isometry X_root_camera = Isometry::Identity();
  X_root_camera.linear().col(0) = side.normalized();  // x right
  X_root_camera.linear().col(2) = z;                  // z forward
  X_root_camera.linear().col(1) = z.cross(X_root_camera.linear().col(0));  // y down
  X_root_camera.translation() = eye;
  return X_root_camera.inverse();
}

Ray pixel_ray(const Intrinsics& in, const Isometry& X_camera_root, const Eigen::Vector2d& pixel) {
  std::vector<cv::Point2d> src{{pixel.x(), pixel.y()}}, dst;
  // The default 5 fixed-point iterations leave ~0.1 px errors at strong distortion.
  cv::undistortPoints(src, dst, cv_camera_matrix(in), cv_distortion(in), cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  const Vec3 d_camera = Vec3(dst[0].x, dst[0].y, 1.0).normalized();
  const Isometry X_root_camera = X_camera_root.inverse();
  return {X_root_camera.translation(), X_root_camera.linear() * d_camera};
}

}  // namespace kinsweep::viz
