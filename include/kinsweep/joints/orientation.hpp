// Orientation joint operations (Sec. III-C3): a measured 3D rotation with an error bound.
//
// Motion set (both operations), eq. (14): JointMotion::rotation = nominal rotation R of
// the child in the joint frame, JointMotion::angle_error = β [rad] >= 0,
//   { R'·p : angle(R·R'^T) <= β }  =  the spherical cap of angular radius β about
//   p* = R·p on the sphere of radius ‖p‖ (for β >= π, the whole sphere).
// Derivations: docs/joints.md#orientation.
#pragma once

#include <string>

#include "kinsweep/joints/pointwise_operation.hpp"

namespace kinsweep {

/// Rot3D1. Motion set: the cap of eq. (14) above. Formula (docs/joints.md#rot3d1,
/// deviating from eq. (15)): the smallest ball holding the cap; for β < π/2 the point
/// cos β·p* with radius ‖p‖·sin β, for β >= π/2 the origin with radius ‖p‖. Eq. (15)
/// centres the ball at p* with radius 2 sin(β/2)‖p‖, which holds the cap too but is
/// never smaller. β = 0 or p = 0 give the point p*. max_points() = 1.
class Rot3D1 final : public PointwiseOperation {
 public:
  JointKind motion_kind() const override { return JointKind::Orientation; }
  std::string name() const override { return "rot3d1"; }
  int max_points() const override { return 1; }
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;
  bool invert(JointMotion& m) const override { m = inverse_orientation_motion(m); return true; }
};

/// Rot3D4, eq. (16) as corrected in docs/joints.md#rot3d4. Motion set: the cap of
/// eq. (14) above. Formula: with e1, e2 ⟂ p*, |e1| = |e2| = ‖p*‖, built from the
/// coordinate axis least aligned with p* (footnote 3),
///   points f2·p* + f3·(±e1 ± e2),  radius f1·‖p‖,
///   f1 = (1 − cos β)/2, f2 = 1 − f1, f3 = sin β (β <= π/2) or 1 (β > π/2).
/// (The printed f3 = √2·sin β is conservative but looser; the printed e2 has length
/// ‖p‖² instead of ‖p‖.) From β >= 1.628 rad, where the square's corners make it
/// looser than the ball about the origin, it returns that ball, radius ‖p‖, as
/// Rot3D1 does. β = 0 or p = 0 give the single point p*. max_points() = 4.
class Rot3D4 final : public PointwiseOperation {
 public:
  JointKind motion_kind() const override { return JointKind::Orientation; }
  std::string name() const override { return "rot3d4"; }
  int max_points() const override { return 4; }
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;
  bool invert(JointMotion& m) const override { m = inverse_orientation_motion(m); return true; }

  /// The β from which Rot3D4 returns the origin ball: cos β = (2√2 − 3)/3.
  static double ball_switch_angle();
};

}  // namespace kinsweep
