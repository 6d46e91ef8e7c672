// Revolute joint operations (Sec. III-C1): SSCHs that cover the arc a point sweeps
// when it turns about a fixed unit axis a through the origin of the joint frame.
//
// Motion set (all three operations): JointMotion::q = [α0, α1] [rad], any width,
//   { X_rev(a, α)·p : α ∈ [α0, α1] },  X_rev(a, α) = rotation by α about a.
//
// Shared conventions (derivations: docs/joints.md#revolute):
// - p = c + e1 with c = (p·a)a its projection on the axis and e1 ⟂ a; ρ = |e1|. The
//   arc lies in the plane through c normal to a, so points are built in that plane
//   and radii scale with ρ, not with |p| as printed in eq. (10)-(11). This is exact
//   and tighter (docs/joints.md#revolute-axial-component).
// - [α0, α1] is split into k = revolute_subarcs(α1 − α0) equal sub-arcs of width
//   <= π (k = 1 or 2); the result is the union of the sub-arc SSCHs (all points, the largest
//   radius). A width >= 2π is the full circle. When k exceeds the capacity
//   max_subarcs given at construction, the result is the ball of radius ρ about c,
//   which holds the whole circle (docs/joints.md#revolute-subarcs).
// - A zero-width interval gives the one point X_rev(a, α0)·p, radius 0; p on the axis
//   up to rounding (ρ <= 1e-12·|c|) gives the point c with radius ρ.
#pragma once

#include <string>

#include "kinsweep/joints/joint_operation.hpp"

namespace kinsweep {

namespace detail {
struct ArcPlan;  // per-motion coefficients of a revolute operation (revolute.cpp)
}  // namespace detail

/// Number of sub-arcs a revolute operation splits an interval of `width` [rad] into:
/// 1 for width <= π, otherwise 2 (= ceil(width/π) below a full turn; a width >= 2π is
/// the full circle, two half circles). Widths <= 0 (or NaN) give 1. So a capacity of
/// max_subarcs = 2 covers every interval.
int revolute_subarcs(double width);

/// Circ1, eq. (10). Motion set: { X_rev(a, α)·p : α ∈ q }. Formula: per sub-arc of
/// half-angle ψ <= π/2, one point at the chord midpoint c + cos ψ·(mid-arc point − c)
/// with radius ρ·sin ψ, the smallest ball that holds the sub-arc (deviation: ρ for ‖p‖).
/// max_points() = max_subarcs.
class Circ1 final : public JointOperation {
 public:
  /// `axis_joint`: unit rotation axis in the joint frame. Throws Error unless it is a
  /// finite unit vector (|‖a‖ − 1| <= 1e-6; it is renormalised) and max_subarcs >= 1.
  explicit Circ1(const Vec3& axis_joint, int max_subarcs = 1);

  JointKind motion_kind() const override { return JointKind::Revolute; }
  std::string name() const override { return "circ1"; }
  int max_points() const override { return max_subarcs_; }
  void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                   std::span<SweepTask> tasks) const override;
  std::optional<double> flops(const JointMotion& motion, const Isometry* X_parent_joint,
                              std::span<const Vec3> in) const override;
  bool invert(JointMotion& m) const override { m = inverse_axis_motion(m); return true; }
  SweepDerivative differentiate(const JointMotion& motion, const Isometry* X_parent_joint, std::span<const Vec3> in,
                                SweepDerivativeSink& sink) const override;
  std::optional<Isometry> transform_at(double q) const override { return Isometry(Eigen::AngleAxisd(q, axis_)); }

 private:
  void plan(const Interval& q, detail::ArcPlan& plan, const Isometry* X_parent_joint = nullptr,
            bool slopes = false) const;

 public:

  const Vec3& axis() const { return axis_; }
  int max_subarcs() const { return max_subarcs_; }

 private:
  Vec3 axis_;
  int max_subarcs_;
};

/// Circ2, eq. (11). Motion set: { X_rev(a, α)·p : α ∈ q }. Formula: per sub-arc of
/// half-angle ψ, with M the mid-arc offset from c and T ⟂ M, |T| = ρ, the segment
///   c + cos²(ψ/2)·M ± sin ψ·T,   radius ρ·sin²(ψ/2) = ρ(1 − cos ψ)/2,
/// i.e. the paper's p^0 + f·p^{1/2}, p^1 + f·p^{1/2} with p^{1/2} replaced by its part
/// perpendicular to the axis. The capsule touches the arc at both ends and the middle.
/// max_points() = 2·max_subarcs.
class Circ2 final : public JointOperation {
 public:
  /// Same preconditions as Circ1.
  explicit Circ2(const Vec3& axis_joint, int max_subarcs = 1);

  JointKind motion_kind() const override { return JointKind::Revolute; }
  std::string name() const override { return "circ2"; }
  int max_points() const override { return 2 * max_subarcs_; }
  void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                   std::span<SweepTask> tasks) const override;
  std::optional<double> flops(const JointMotion& motion, const Isometry* X_parent_joint,
                              std::span<const Vec3> in) const override;
  bool invert(JointMotion& m) const override { m = inverse_axis_motion(m); return true; }
  SweepDerivative differentiate(const JointMotion& motion, const Isometry* X_parent_joint, std::span<const Vec3> in,
                                SweepDerivativeSink& sink) const override;
  std::optional<Isometry> transform_at(double q) const override { return Isometry(Eigen::AngleAxisd(q, axis_)); }
  const JointOperation* one_point_variant() const override { return one_point_.get(); }

 private:
  void plan(const Interval& q, detail::ArcPlan& plan, const Isometry* X_parent_joint = nullptr,
            bool slopes = false) const;

 public:

  const Vec3& axis() const { return axis_; }
  int max_subarcs() const { return max_subarcs_; }

 private:
  Vec3 axis_;
  int max_subarcs_;
  std::shared_ptr<const JointOperation> one_point_;  // Circ1 about the same axis
};

/// CircN, docs/joints.md#circn (not in the paper). Motion set: { X_rev(a, α)·p : α ∈ q }.
/// Formula: N >= 2 points per sub-arc. The sub-arc (half-angle ψ) is cut into N − 1
/// pieces of half-angle χ = ψ/(N − 1); the points are a polyline on the lines that
/// carry the Circ2 segments of the pieces:
///   end vertices:      the outer Circ2 end points of the two end pieces,
///   interior vertices: at the piece boundaries, at distance ρ(1 + cos χ)/(2 cos χ)
///                      from c,
///   radius:            ρ(1 − cos χ)/2 = ρ·sin²(χ/2).
/// N = 2 is Circ2. The radius falls as 1/(N − 1)²; see docs/joints.md#tightness for
/// measured figures. max_points() = N·max_subarcs.
class CircN final : public JointOperation {
 public:
  /// Same preconditions as Circ1, and n >= 2 (throws Error otherwise).
  CircN(const Vec3& axis_joint, int n, int max_subarcs = 1);

  /// "circn:<N>", the spec string parse_operation_spec() accepts.
  JointKind motion_kind() const override { return JointKind::Revolute; }
  std::string name() const override;
  int max_points() const override { return n_ * max_subarcs_; }
  void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                   std::span<SweepTask> tasks) const override;
  std::optional<double> flops(const JointMotion& motion, const Isometry* X_parent_joint,
                              std::span<const Vec3> in) const override;
  bool invert(JointMotion& m) const override { m = inverse_axis_motion(m); return true; }
  SweepDerivative differentiate(const JointMotion& motion, const Isometry* X_parent_joint, std::span<const Vec3> in,
                                SweepDerivativeSink& sink) const override;
  std::optional<Isometry> transform_at(double q) const override { return Isometry(Eigen::AngleAxisd(q, axis_)); }
  const JointOperation* one_point_variant() const override { return one_point_.get(); }

 private:
  void plan(const Interval& q, detail::ArcPlan& plan, const Isometry* X_parent_joint = nullptr,
            bool slopes = false) const;

 public:

  const Vec3& axis() const { return axis_; }
  int points_per_arc() const { return n_; }
  int max_subarcs() const { return max_subarcs_; }

 private:
  Vec3 axis_;
  int n_;
  int max_subarcs_;
  std::shared_ptr<const JointOperation> one_point_;  // Circ1 about the same axis
};

}  // namespace kinsweep
