// Prismatic joint operations (Sec. III-C2): SSCHs that cover the segment a point
// sweeps when it slides along a fixed unit axis a of the joint frame.
//
// Motion set (both operations): JointMotion::q = [d0, d1] [m],
//   { p + d·a : d ∈ [d0, d1] }.
//
// Every output point is p + d·a for an end or the midpoint d, so with the fixed transform
// X = (R, t) folded in it is R·p + (R·(d·a) + t): one linear map for every point and a
// translation per output, planned once per sweep_batch() call and run in SIMD lanes
// (simd/point_kernels.hpp).
#pragma once

#include <string>

#include "kinsweep/joints/joint_operation.hpp"

namespace kinsweep {

/// Trans1, eq. (12). Motion set: { p + d·a : d ∈ q }. Formula: one point
/// p + ½(d0 + d1)·a, radius ½(d1 − d0). max_points() = 1.
class Trans1 final : public JointOperation {
 public:
  /// `axis_joint`: unit translation axis in the joint frame. Throws Error unless it is
  /// a finite unit vector (|‖a‖ − 1| <= 1e-6; it is renormalised).
  explicit Trans1(const Vec3& axis_joint);

  JointKind motion_kind() const override { return JointKind::Prismatic; }
  std::string name() const override { return "trans1"; }
  int max_points() const override { return 1; }
  void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                   std::span<SweepTask> tasks) const override;
  std::optional<double> flops(const JointMotion& motion, const Isometry* X_parent_joint,
                              std::span<const Vec3> in) const override;
  bool invert(JointMotion& m) const override { m = inverse_axis_motion(m); return true; }
  SweepDerivative differentiate(const JointMotion& motion, const Isometry* X_parent_joint, std::span<const Vec3> in,
                                SweepDerivativeSink& sink) const override;
  std::optional<Isometry> transform_at(double q) const override { return Isometry(Eigen::Translation3d(q * axis_)); }

  const Vec3& axis() const { return axis_; }

 private:
  Vec3 axis_;
};

/// Trans2, eq. (13). Motion set: { p + d·a : d ∈ q }. Formula: the exact segment,
/// points p + d0·a and p + d1·a, radius 0 (one point for a zero-width interval).
/// max_points() = 2.
class Trans2 final : public JointOperation {
 public:
  /// Same preconditions as Trans1.
  explicit Trans2(const Vec3& axis_joint);

  JointKind motion_kind() const override { return JointKind::Prismatic; }
  std::string name() const override { return "trans2"; }
  int max_points() const override { return 2; }
  void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                   std::span<SweepTask> tasks) const override;
  std::optional<double> flops(const JointMotion& motion, const Isometry* X_parent_joint,
                              std::span<const Vec3> in) const override;
  bool invert(JointMotion& m) const override { m = inverse_axis_motion(m); return true; }
  SweepDerivative differentiate(const JointMotion& motion, const Isometry* X_parent_joint, std::span<const Vec3> in,
                                SweepDerivativeSink& sink) const override;
  std::optional<Isometry> transform_at(double q) const override { return Isometry(Eigen::Translation3d(q * axis_)); }

  const Vec3& axis() const { return axis_; }

 private:
  Vec3 axis_;
};

}  // namespace kinsweep
