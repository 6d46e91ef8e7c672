// A user-defined joint type: the screw (helical) joint. Worked example for
// docs/custom-joints.md.
#pragma once

#include <string>

#include "kinsweep/joints/pointwise_operation.hpp"

namespace screw_example {

using kinsweep::JointMotion;
using kinsweep::PointSweep;
using kinsweep::Vec3;

/// Screw joint about the z axis of its frame C_{i*}:
///   X(α)·p = R_z(α)·p + pitch·α·ẑ,   α ∈ JointMotion::q = [α0, α1]   [rad, m/rad].
///
/// Motion set covered (eq. (5)): the helix {X(α)·p : α ∈ [α0, α1]} of one point p.
///
/// Formula: split [α0, α1] into n equal pieces of width δ. On piece k, the horizontal
/// part R_z(α)·p⊥ stays on an arc of radius ρ = |p⊥| and half-angle φ = δ/2. That arc
/// lies in the Circ2 capsule seg[c⁻, c⁺] ⊕ B(f·ρ), with f = (1 − cos φ)/2 and
/// c± = R_z(α_k or α_{k+1})·p⊥ + f·R_z(α_mid)·p⊥. The axial part p_z + pitch·α stays in
/// the segment [p_z + pitch·α_k, p_z + pitch·α_{k+1}]. The Minkowski sum of the two
/// sets, conv{c± + h·ẑ} ⊕ B(f·ρ), contains the helix piece. The hull of all pieces'
/// points, with the same radius, contains the union. Each piece needs φ ≤ π/2; wider
/// pieces fall back to the square [−ρ, ρ]² × [axial segment] (8 points, radius 0).
/// Derivation: docs/custom-joints.md.
///
/// Writes at most max(4n, 8) points, never allocates, keeps no state.
class ScrewJoint final : public kinsweep::PointwiseOperation {
 public:
  /// pitch: axial travel per radian [m/rad] (lead / 2π); pieces >= 1.
  /// Throws kinsweep::Error on a non-finite pitch or pieces < 1.
  ScrewJoint(double pitch, int pieces);

  kinsweep::JointKind motion_kind() const override { return kinsweep::JointKind::Custom; }
  /// "screw:<pieces>": the spec string of the type registered as "screw" (main.cpp).
  std::string name() const override { return "screw:" + std::to_string(pieces_); }
  int max_points() const override { return pieces_ * 4 > 8 ? pieces_ * 4 : 8; }
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  /// Its flops, for `kinsweep bench`'s count.
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;
  /// X(α): R_z(α) and α·pitch along z. Frame poses (and so drawings) place the child with it.
  std::optional<kinsweep::Isometry> transform_at(double alpha) const override;

  /// The exact motion X(α)·p_child, for validation.
  Vec3 transform(double alpha, const Vec3& p_child) const;

  double pitch() const { return pitch_; }

 private:
  double pitch_;
  int pieces_;
};

}  // namespace screw_example
