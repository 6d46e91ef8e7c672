// Camera pose from labelled points (Sec. IV of the paper, Fig. 5): 3D points of the model and
// where the user saw them in the camera image; the pose whose projection fits them best.
// Method and accuracy: docs/ar-validation.md.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinsweep/core/types.hpp"
#include "kinsweep/viz/camera.hpp"

namespace kinsweep::viz {

/// One label: a model point and its pixel in the camera image. `point` is in the reference
/// frame of the solve: the root frame for a fixed camera, or the frame the camera is attached
/// to (see labels_file.hpp for how link-frame labels are brought there).
struct Correspondence {
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  Vec3 point = Vec3::Zero();
  std::string name;  ///< optional, for messages
};

struct CalibrateOptions {
  /// Robust fit (cv::solvePnPRansac, EPnP on minimal sets) before the refinement; labels with
  /// a residual above ransac_threshold_px are outliers and left out of the refinement.
  bool ransac = false;
  double ransac_threshold_px = 8.0;
  int ransac_iterations = 1000;
  double ransac_confidence = 0.999;
  /// Levenberg–Marquardt refinement (cv::solvePnPRefineLM) iteration cap.
  int refine_iterations = 100;
  /// Warn when the condition number of the column-scaled J^T J exceeds this: some direction of
  /// the pose is then barely constrained by the labels.
  double condition_warning = 1e4;
  /// Warn when the depth spread (std of z_camera / mean z_camera) is below this.
  double depth_spread_warning = 0.05;
  /// Warn when the rms residual exceeds this [px] (mislabelled points, wrong intrinsics).
  double rms_warning_px = 5.0;
};

/// The fitted pose and how well the labels determine it.
struct CameraPose {
  Isometry X_camera_ref = Isometry::Identity();  ///< reference frame (root or attached frame) to camera
  double rms_px = 0.0;                           ///< over the inliers
  std::vector<double> residuals_px;              ///< per label (outliers included), image distance
  std::vector<bool> inliers;                     ///< all true without RANSAC
  int inlier_count = 0;
  /// Covariance of the pose error δ = [δθ (rad, rotation of the camera about the camera's
  /// x, y, z axes); δc (m, camera centre in the reference frame)], from the refinement's
  /// Jacobian: (J^T J)^-1 σ², σ² = Σ r² / (2n - 6) (first order; needs n >= 4 inliers,
  /// else NaN).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Vec3 std_position_m = Vec3::Zero();    ///< sqrt of the δc diagonal, reference-frame axes
  Vec3 std_rotation_rad = Vec3::Zero();  ///< sqrt of the δθ diagonal, camera axes
  double condition_number = 0.0;         ///< of the column-scaled J^T J
  std::vector<std::string> warnings;     ///< each names the reason (degenerate set, large residual)
};

/// Fits the camera pose to the labels: SQPnP (globally optimal, any n >= 3) or RANSAC+EPnP,
/// then Levenberg–Marquardt refinement of the reprojection error. Throws Error for fewer than
/// 3 labels, NaN/infinite values, invalid intrinsics, or when no pose puts the points in front
/// of the camera. Three labels, collinear or coplanar-ish points, points at nearly one depth and
/// an ill-conditioned J^T J give warnings, not errors.
CameraPose calibrate(const Intrinsics& intrinsics, std::span<const Correspondence> labels,
                     const CalibrateOptions& options = {});

/// Position error ‖c_a − c_b‖ [m] of the camera centres of two poses X_camera_ref.
double position_error(const Isometry& X_a, const Isometry& X_b);
/// Angle [rad] of the relative rotation of two poses X_camera_ref.
double rotation_error(const Isometry& X_a, const Isometry& X_b);

}  // namespace kinsweep::viz
