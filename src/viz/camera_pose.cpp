#include "kinsweep/viz/camera_pose.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <opencv2/calib3d.hpp>

#include "kinsweep/core/error.hpp"

namespace kinsweep::viz {
namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string label_name(std::span<const Correspondence> labels, std::size_t i) {
  return labels[i].name.empty() ? "label " + std::to_string(i) : "label " + std::to_string(i) + " ('" + labels[i].name + "')";
}

std::string fmt(double x, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << x;
  return s.str();
}

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Shape of the point set: collinear and coplanar sets leave pose directions undetermined or
// ambiguous under noise.
void check_geometry(std::span<const Correspondence> labels, std::vector<std::string>& warnings) {
  const std::size_t n = labels.size();
  if (n == 3)
    warnings.push_back("only 3 labels: three points admit up to 4 poses (P3P), the fit may pick a wrong one "
                       "and there is no redundancy to detect it; label at least 4, better 6 or more points");
  Vec3 mean = Vec3::Zero();
  for (const auto& l : labels) mean += l.point;
  mean /= static_cast<double>(n);
  Eigen::MatrixXd A(static_cast<Eigen::Index>(n), 3);
  for (std::size_t i = 0; i < n; ++i) A.row(static_cast<Eigen::Index>(i)) = (labels[i].point - mean).transpose();
  const Vec3 s = Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
  if (s(0) < 1e-6) {
    warnings.push_back("all labelled points coincide: the pose is undetermined");
  } else if (s(1) < 1e-3 * s(0)) {
    warnings.push_back("labelled points are collinear: the rotation about their line is undetermined; "
                       "label points spread in all 3 dimensions");
  } else if (n > 3 && s(2) < 0.02 * s(0)) {
    warnings.push_back("labelled points are nearly coplanar (thickness " + fmt(100 * s(2) / s(0), 2) +
                       "% of their extent): the pose may flip under small label errors; label points "
                       "spread in all 3 dimensions");
  }
}

}  // namespace

double position_error(const Isometry& X_a, const Isometry& X_b) {
  return (X_a.inverse().translation() - X_b.inverse().translation()).norm();
}

double rotation_error(const Isometry& X_a, const Isometry& X_b) {
  return Eigen::AngleAxisd(X_a.linear() * X_b.linear().transpose()).angle();
}

CameraPose calibrate(const Intrinsics& intrinsics, std::span<const Correspondence> labels,
                     const CalibrateOptions& options) {
  validate(intrinsics, "calibrate: intrinsics");
  const std::size_t n = labels.size();
  require(n >= 3, "calibrate: " + std::to_string(n) +
                      " labels given, at least 3 are needed (a pose has 6 degrees of freedom, each label fixes 2)");
  for (std::size_t i = 0; i < n; ++i) {
    require(labels[i].pixel.allFinite(), "calibrate: " + label_name(labels, i) + ": pixel is NaN or infinite");
    require(labels[i].point.allFinite(), "calibrate: " + label_name(labels, i) + ": point is NaN or infinite");
  }

  CameraPose pose;
  check_geometry(labels, pose.warnings);

  const cv::Mat K = (cv::Mat_<double>(3, 3) << intrinsics.fx, 0, intrinsics.cx, 0, intrinsics.fy, intrinsics.cy, 0, 0, 1);
  cv::Mat dist(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) dist.at<double>(0, i) = intrinsics.distortion[static_cast<std::size_t>(i)];
  std::vector<cv::Point3d> object(n);
  std::vector<cv::Point2d> image(n);
  for (std::size_t i = 0; i < n; ++i) {
    object[i] = {labels[i].point.x(), labels[i].point.y(), labels[i].point.z()};
    image[i] = {labels[i].pixel.x(), labels[i].pixel.y()};
  }

  cv::Mat rvec, tvec;
  pose.inliers.assign(n, true);
  bool ransac = options.ransac;
  if (ransac && n < 6) {
    pose.warnings.push_back("RANSAC needs at least 6 labels to tell outliers apart, " + std::to_string(n) +
                            " given: fitted all labels instead");
    ransac = false;
  }
  try {
    if (ransac) {
      std::vector<int> inlier_index;
      const bool ok = cv::solvePnPRansac(object, image, K, dist, rvec, tvec, false, options.ransac_iterations,
                                         static_cast<float>(options.ransac_threshold_px), options.ransac_confidence,
                                         inlier_index, cv::SOLVEPNP_EPNP);
      if (ok) {
        std::fill(pose.inliers.begin(), pose.inliers.end(), false);
        for (int i : inlier_index) pose.inliers[static_cast<std::size_t>(i)] = true;
      }
      if (!ok || inlier_index.size() < 4) throw Error("calibrate: RANSAC found no pose with at least 4 inlier labels "
                                                      "(threshold " + fmt(options.ransac_threshold_px) + " px)");
    }
  } catch (const cv::Exception& e) {
    throw Error(std::string("calibrate: RANSAC failed (degenerate labels?): ") + e.what());
  }

  std::vector<cv::Point3d> in_object;
  std::vector<cv::Point2d> in_image;
  for (std::size_t i = 0; i < n; ++i)
    if (pose.inliers[i]) in_object.push_back(object[i]), in_image.push_back(image[i]);
  const std::size_t m = in_object.size();
  pose.inlier_count = static_cast<int>(m);

  // Starting poses, each refined by LM; the lowest reprojection error with every point in front
  // wins. SQPnP alone is not enough: it is optimal for an algebraic error, and with few labels
  // (4-8) and pixel noise its answer can sit in the basin of a wrong local minimum of the
  // reprojection error (a flipped pose). The P3P solutions of all triples cover those basins.
  std::vector<std::pair<cv::Mat, cv::Mat>> starts;
  if (ransac) starts.emplace_back(rvec.clone(), tvec.clone());
  auto add_generic = [&](const std::vector<cv::Point3d>& o, const std::vector<cv::Point2d>& im, int flag) {
    try {
      std::vector<cv::Mat> rs, ts;
      cv::solvePnPGeneric(o, im, K, dist, rs, ts, false, static_cast<cv::SolvePnPMethod>(flag));
      for (std::size_t k = 0; k < rs.size(); ++k) starts.emplace_back(rs[k], ts[k]);
    } catch (const cv::Exception&) {
      // A solver that rejects this configuration contributes no start.
    }
  };
  add_generic(in_object, in_image, cv::SOLVEPNP_SQPNP);
  if (m >= 4) add_generic(in_object, in_image, cv::SOLVEPNP_EPNP);
  if (m <= 8) {
    for (std::size_t a = 0; a < m; ++a)
      for (std::size_t b = a + 1; b < m; ++b)
        for (std::size_t c = b + 1; c < m; ++c)
          add_generic({in_object[a], in_object[b], in_object[c]}, {in_image[a], in_image[b], in_image[c]},
                      cv::SOLVEPNP_AP3P);
  }
  require(!starts.empty(), "calibrate: no pose found for the " + std::to_string(m) + " labels (degenerate labels?)");

  double best_cost = std::numeric_limits<double>::infinity();
  cv::Mat best_r, best_t;
  const cv::TermCriteria lm(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, options.refine_iterations, 1e-12);
  for (auto& [r, t] : starts) {
    cv::Mat r64, t64;
    r.convertTo(r64, CV_64F);
    t.convertTo(t64, CV_64F);
    if (!cv::checkRange(r64) || !cv::checkRange(t64)) continue;
    try {
      cv::solvePnPRefineLM(in_object, in_image, K, dist, r64, t64, lm);
    } catch (const cv::Exception&) {
      continue;
    }
    cv::Mat R;
    cv::Rodrigues(r64, R);
    bool in_front = true;
    for (const auto& p : in_object) {
      const cv::Mat pc = R * (cv::Mat_<double>(3, 1) << p.x, p.y, p.z) + t64;
      in_front = in_front && pc.at<double>(2) > 0;
    }
    if (!in_front) continue;
    std::vector<cv::Point2d> proj;
    cv::projectPoints(in_object, r64, t64, K, dist, proj);
    double cost = 0;
    for (std::size_t i = 0; i < m; ++i) cost += std::pow(cv::norm(proj[i] - in_image[i]), 2);
    if (cost < best_cost) best_cost = cost, best_r = r64, best_t = t64;
  }
  require(!best_r.empty(), "calibrate: no pose puts all labelled points in front of the camera");
  rvec = best_r;
  tvec = best_t;

  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Mat3 R_camera_ref;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_camera_ref(r, c) = R_cv.at<double>(r, c);
  pose.X_camera_ref = Isometry::Identity();
  pose.X_camera_ref.linear() = R_camera_ref;
  pose.X_camera_ref.translation() = Vec3(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  require(pose.X_camera_ref.matrix().allFinite(), "calibrate: the fit gave a non-finite pose (degenerate labels)");

  // Residuals of every label, and the camera-frame depths of the inliers.
  std::vector<double> depth;
  std::vector<Vec3> p_ref(n);
  for (std::size_t i = 0; i < n; ++i) p_ref[i] = labels[i].point;
  const auto pixels = project(intrinsics, pose.X_camera_ref, p_ref);
  pose.residuals_px.resize(n);
  double ssr = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double z = (pose.X_camera_ref * labels[i].point).z();
    if (pose.inliers[i]) {
      require(z > 0, "calibrate: " + label_name(labels, i) +
                         " lies behind the fitted camera: the labels admit no consistent pose");
      depth.push_back(z);
    }
    pose.residuals_px[i] = z > 0 ? (pixels[i] - labels[i].pixel).norm() : std::numeric_limits<double>::infinity();
    if (pose.inliers[i]) ssr += pose.residuals_px[i] * pose.residuals_px[i];
  }
  pose.rms_px = std::sqrt(ssr / static_cast<double>(m));

  // Jacobian of the inliers' pixels by δ = [δθ; δc]. cv::projectPoints gives ∂pixel/∂tvec, which
  // is ∂pixel/∂p_camera (p_camera = R p + t), distortion included; with the camera perturbed as
  // R_ref_camera·Exp(δθ), c + δc: ∂p_camera/∂δθ = [p_camera]×, ∂p_camera/∂δc = −R_camera_ref.
  std::vector<cv::Point2d> unused;
  cv::Mat J_cv;
  cv::projectPoints(in_object, rvec, tvec, K, dist, unused, J_cv);
  Eigen::MatrixXd J(static_cast<Eigen::Index>(2 * m), 6);
  for (std::size_t i = 0; i < m; ++i) {
    Eigen::Matrix<double, 2, 3> d_pixel_d_p;
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c) d_pixel_d_p(r, c) = J_cv.at<double>(static_cast<int>(2 * i) + r, 3 + c);
    const Vec3 p_camera = pose.X_camera_ref * Vec3(in_object[i].x, in_object[i].y, in_object[i].z);
    J.block<2, 3>(static_cast<Eigen::Index>(2 * i), 0) = d_pixel_d_p * skew(p_camera);
    J.block<2, 3>(static_cast<Eigen::Index>(2 * i), 3) = -d_pixel_d_p * R_camera_ref;
  }
  const Mat6 JtJ = J.transpose() * J;
  const Eigen::Matrix<double, 6, 1> scale = JtJ.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Mat6 JtJ_scaled = scale.asDiagonal() * JtJ * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Mat6> eig(JtJ_scaled);
  const double lmin = eig.eigenvalues()(0), lmax = eig.eigenvalues()(5);
  pose.condition_number = lmin > 0 ? lmax / lmin : std::numeric_limits<double>::infinity();
  // (J^T J)^-1 through the scaled matrix: better conditioned, same result.
  const Mat6 JtJ_inv = lmin > 0 ? Mat6(scale.asDiagonal() * eig.eigenvectors() *
                                       eig.eigenvalues().cwiseInverse().asDiagonal() *
                                       eig.eigenvectors().transpose() * scale.asDiagonal())
                                : Mat6::Constant(kNaN);
  const double sigma2 = m >= 4 ? ssr / static_cast<double>(2 * m - 6) : kNaN;
  pose.covariance = JtJ_inv * sigma2;
  for (int k = 0; k < 3; ++k) {
    pose.std_rotation_rad(k) = std::sqrt(pose.covariance(k, k));
    pose.std_position_m(k) = std::sqrt(pose.covariance(3 + k, 3 + k));
  }

  if (!(pose.condition_number <= options.condition_warning)) {
    // What a 1 px label error does along the weakest direction: a figure the user can judge.
    const Vec3 pos_1px(std::sqrt(JtJ_inv(3, 3)), std::sqrt(JtJ_inv(4, 4)), std::sqrt(JtJ_inv(5, 5)));
    const Vec3 rot_1px(std::sqrt(JtJ_inv(0, 0)), std::sqrt(JtJ_inv(1, 1)), std::sqrt(JtJ_inv(2, 2)));
    pose.warnings.push_back("poorly conditioned fit (condition number of J^T J " + fmt(pose.condition_number) +
                            "): some pose direction is barely constrained; 1 px of label noise gives ~" +
                            fmt(pos_1px.norm()) + " m / " + fmt(rot_1px.norm() * 180 / M_PI) +
                            " deg camera error; label more points spread in depth and across the image");
  }
  if (depth.size() >= 2) {
    double mean = 0, var = 0;
    for (double z : depth) mean += z;
    mean /= static_cast<double>(depth.size());
    for (double z : depth) var += (z - mean) * (z - mean);
    const double spread = std::sqrt(var / static_cast<double>(depth.size())) / mean;
    if (spread < options.depth_spread_warning)
      pose.warnings.push_back("labelled points are at nearly the same depth (spread " + fmt(100 * spread, 2) +
                              "% of the distance): distance and tilt of the camera are poorly determined; "
                              "add points nearer to and farther from the camera");
  }
  if (pose.rms_px > options.rms_warning_px) {
    std::size_t worst = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (pose.inliers[i] && pose.residuals_px[i] > pose.residuals_px[worst]) worst = i;
    pose.warnings.push_back("large residuals (rms " + fmt(pose.rms_px) + " px, worst " + label_name(labels, worst) +
                            " at " + fmt(pose.residuals_px[worst]) +
                            " px): check the labels, the intrinsics and the model configuration");
  }
  if (options.ransac && m < n)
    pose.warnings.push_back(std::to_string(n - m) + " of " + std::to_string(n) + " labels rejected as outliers (residual > " +
                            fmt(options.ransac_threshold_px) + " px)");
  return pose;
}

}  // namespace kinsweep::viz
