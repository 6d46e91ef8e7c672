// Prismatic joint operations (Sec. III-C2): SSCHs that cover the segment a point
// sweeps when it slides along a fixed unit axis a of the joint frame.
//
// Motion set (both operations): JointMotion::q = [d0, d1] [m],
//   { p + d·a : d ∈ [d0, d1] }.
#pragma once

#include <string>

#include "kinsweep/joints/pointwise_operation.hpp"

namespace kinsweep {

/// Trans1, eq. (12). Motion set: { p + d·a : d ∈ q }. Formula: one point
/// p + ½(d0 + d1)·a, radius ½(d1 − d0). max_points() = 1.
class Trans1 final : public PointwiseOperation {
 public:
  /// `axis_joint`: unit translation axis in the joint frame. Throws Error unless it is
  /// a finite unit vector (|‖a‖ − 1| <= 1e-6; it is renormalised).
  explicit Trans1(const Vec3& axis_joint);

  JointKind motion_kind() const override { return JointKind::Prismatic; }
  std::string name() const override { return "trans1"; }
  int max_points() const override { return 1; }
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;
  bool invert(JointMotion& m) const override { m = inverse_axis_motion(m); return true; }
  std::optional<Isometry> transform_at(double q) const override { return Isometry(Eigen::Translation3d(q * axis_)); }

  const Vec3& axis() const { return axis_; }

 private:
  Vec3 axis_;
};

/// Trans2, eq. (13). Motion set: { p + d·a : d ∈ q }. Formula: the exact segment,
/// points p + d0·a and p + d1·a, radius 0 (one point for a zero-width interval).
/// max_points() = 2.
class Trans2 final : public PointwiseOperation {
 public:
  /// Same preconditions as Trans1.
  explicit Trans2(const Vec3& axis_joint);

  JointKind motion_kind() const override { return JointKind::Prismatic; }
  std::string name() const override { return "trans2"; }
  int max_points() const override { return 2; }
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;
  bool invert(JointMotion& m) const override { m = inverse_axis_motion(m); return true; }
  std::optional<Isometry> transform_at(double q) const override { return Isometry(Eigen::Translation3d(q * axis_)); }

  const Vec3& axis() const { return axis_; }

 private:
  Vec3 axis_;
};

}  // namespace kinsweep
