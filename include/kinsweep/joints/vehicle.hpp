// Vehicle joint operations (Sec. III-C5 to III-C7): the braking motion of a planar
// vehicle, from its pose at the start of braking (the joint frame: reference point at
// the origin, heading along +x). Motion is in the x-y plane; z is untouched.
//
// JointMotion fields read: s = signed braking arc length [m], alpha = heading change
// [rad], phi = direction of travel relative to the vehicle's x axis [rad] (only the
// *_omni operations read phi). Derivations and proofs: docs/joints.md#vehicle.
//
// Circular braking, eq. (21):
//   Q_circ = { X_veh(λs', λα') : λ ∈ [0, 1], s' ∈ s, α' ∈ alpha },
// with X_veh+ (eq. (23), φ' ∈ phi fixed during one motion) for omnidirectional
// vehicles. Every operation here covers Q_circ; the Vehicle_x ones cover more.
#pragma once

#include <string>

#include "kinsweep/joints/pointwise_operation.hpp"
#include "kinsweep/joints/revolute.hpp"

namespace kinsweep {

/// X_veh(s, α), eq. (20): rotation by α about z and translation
/// s·sinc(α/2)·(cos(α/2), sin(α/2), 0), the end pose after an arc of length s that
/// turns the heading by α (a straight line for α = 0, a turn on the spot for s = 0).
Isometry vehicle_transform(double s, double alpha);

/// X_veh+(φ, s, α), eq. (23): as vehicle_transform but travelling in direction φ of
/// the vehicle frame: X_veh+(φ, s, α) = R_z(φ)·X_veh(s, α)·R_z(−φ).
Isometry omni_vehicle_transform(double phi, double s, double alpha);

/// A part λ ∈ [λ0, λ1] of eq. (21)'s arcs as whole arcs from a later start. Arcs of one
/// curvature and one travel direction compose (a one-parameter group; X_veh+ is X_veh
/// conjugated by R_z(φ')):
///   X_veh+(φ', λs', λα') = X_veh+(φ', λ0·s', λ0·α')·X_veh+(φ', μs', μα'),  μ = λ − λ0 ∈ [0, λ1 − λ0],
/// so a point's part lies in X_veh+(φ', λ0·s', λ0·α')·Y, Y = Q_circ of `part` (the arcs
/// (λ1 − λ0)·(s × alpha), every φ' of phi), which every vehicle operation covers. X_start
/// is the start of the lowest corner's part, X_veh+(phi.lo, λ0·s.lo, λ0·alpha.lo); the
/// other corners' starts lie within vehicle_arc_part_slack() of it, for the points of Y.
/// For an operation that ignores phi, phi must be [0, 0] (the cycle refuses anything
/// else: JointOperation::sweeps_travel_direction). Returns false when m.fraction is the
/// whole arc: then sweep m itself.
bool vehicle_arc_part(const JointMotion& m, JointMotion* part, Isometry* X_start);

/// How far the start of any corner's part, X_veh+(φ', λ0·s', λ0·α'), moves a point y of
/// the part's motions from X_start·y, for |y_xy| <= reach (the vehicle frame's x-y distance):
///   λ0·(w_s + λ0·max|s|·w_α/2) + λ0·w_α·reach + λ0·max|s|·w_φ
/// (the translation's derivatives are at most 1 in s and |s|/2 in α, and it turns with φ';
/// the rotation turns y by at most λ0·w_α). 0 for point intervals. docs/subdivision.md#vehicles.
double vehicle_arc_part_slack(const JointMotion& m, double reach);

/// Vehicle_x, eq. (19) as corrected in docs/joints.md#vehicle-x (the printed
/// Circ2 ∘ Trans2 misses circular braking of points away from the reference point).
///
/// Motion set: every planar motion from the joint frame that keeps the heading θ(t)
/// within H = [min(0, α0), max(0, α1)], moves the reference point along the heading
/// and does not reverse, with signed path length within [s_min, s_max] =
/// [min(0, s0), max(0, s1)]. It contains Q_circ (eq. (21)).
///
/// Formula: A = Circ2(z, H)·p (rotation about the start); D = the SSCH of 0 and the
/// points of Circ2(z, H)·(s_max, 0, 0) and Circ2(z, H)·(s_min, 0, 0), with the larger
/// of their radii (the reachable reference points; a side with s = 0 is dropped);
/// result A ⊕ D: every sum of a point of A and one of D, radius r_A + r_D.
/// A heading range wider than π needs 2 sub-arcs; beyond the capacity, A falls back to
/// the ball of radius ρ = |p_xy| about (0, 0, p_z) and D to the ball of radius
/// max(s_max, −s_min) about 0. max_points() = 2c·(1 + 4c), c = min(max_subarcs, 2).
/// No invert(): driven back from its end, a motion's heading spans H − θ_end, a set
/// of another form.
class VehicleX final : public PointwiseOperation {
 public:
  /// Throws Error unless max_subarcs >= 1.
  explicit VehicleX(int max_subarcs = 1);

  JointKind motion_kind() const override { return JointKind::Vehicle; }
  std::string name() const override { return "vehicle_x"; }
  int max_points() const override;
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;

  int max_subarcs() const { return max_subarcs_; }

 private:
  int max_subarcs_;
  Circ2 arc_;  // about z, capacity min(max_subarcs, 2)
};

/// Omnidirectional Vehicle_x (Sec. III-C7), docs/joints.md#vehicle-x-omni.
///
/// Motion set: as VehicleX, but the reference point moves in direction θ(t) + φ(t)
/// with φ(t) ∈ phi (any variation in time); a fixed φ is phi.lo == phi.hi. It
/// contains eq. (21) with X_veh+ for every φ' ∈ phi.
///
/// Formula: as VehicleX with D's arcs taken over the direction range
/// [phi.lo + min(0, α0), phi.hi + max(0, α1)]. max_points() as VehicleX.
class VehicleXOmni final : public PointwiseOperation {
 public:
  /// Throws Error unless max_subarcs >= 1.
  explicit VehicleXOmni(int max_subarcs = 1);

  JointKind motion_kind() const override { return JointKind::Vehicle; }
  bool sweeps_travel_direction() const override { return true; }
  std::string name() const override { return "vehicle_x_omni"; }
  int max_points() const override;
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;

  int max_subarcs() const { return max_subarcs_; }

 private:
  int max_subarcs_;
  Circ2 arc_;  // about z, capacity min(max_subarcs, 2)
};

/// Vehicle_circ(L), eq. (22), docs/joints.md#vehicle-circ. Motion set: Q_circ.
///
/// Formula (as printed, with ρ = |p_xy| in place of ‖p‖): the start point p, for each
/// corner (s_i, α_j) of s × alpha the end point X_veh(s_i, α_j)·p and the L apexes
///   V^l = X_veh(l·s_i/L, l·α_j/L)·U,  U = p + ½·Q(α_j/L)·(X_veh(s_i/L, α_j/L)·p − p),
///   Q(α) = [1, tan(α/2); −tan(α/2), 1] on x-y,
/// which enclose the arc p travels for that corner; radius
///   r = (1/6)·(w/2)²·max|s| + (1 − cos(w/2))·ρ,  w = α1 − α0,
/// bounds the distance of the motions in between from the corners' hull.
/// 4L + 5 points; equal ends of an interval and the still corner (0, 0) are not
/// repeated. Deviation for large turns (the tangent apexes run off as a segment's turn
/// nears π, and flip to the inner side beyond): every corner uses L·k segments,
/// k = min(max_subarcs, ceil(max|α_j| / (L·π/2))); if a segment would still turn by
/// more than 2π/3, the result is the ball of radius ρ + max|s| about (0, 0, p_z).
/// max_points() = 4·L·max_subarcs + 5.
class VehicleCirc final : public JointOperation {
 public:
  /// Throws Error unless L >= 1 and max_subarcs >= 1.
  explicit VehicleCirc(int L, int max_subarcs = 1);

  /// "vehicle_circ:<L>", the spec string parse_operation_spec() accepts.
  JointKind motion_kind() const override { return JointKind::Vehicle; }
  std::string name() const override;
  int max_points() const override;
  void sweep_batch(const JointMotion& motion, const Isometry* X_parent_joint,
                   std::span<SweepTask> tasks) const override;
  std::optional<double> flops(const JointMotion& motion, const Isometry* X_parent_joint,
                              std::span<const Vec3> in) const override;
  bool invert(JointMotion& m) const override { m = inverse_vehicle_motion(m); return true; }

  int segments() const { return L_; }
  int max_subarcs() const { return max_subarcs_; }

 private:
  int L_;
  int max_subarcs_;
};

/// Omnidirectional Vehicle_circ(L) (Sec. III-C7), docs/joints.md#vehicle-circ-omni.
/// Motion set: { X_veh+(φ', λs', λα') : λ ∈ [0,1], s' ∈ s, α' ∈ alpha, φ' ∈ phi }.
///
/// Fixed φ (phi.lo == phi.hi): VehicleCirc applied to R_z(−φ)·p, mapped back by
/// R_z(φ) (X_veh+ is X_veh conjugated by R_z(φ)); 4L + 5 points, exact same bound.
/// φ interval of width w_φ: the union of that construction at the m + 1 directions
/// φ_k = phi.lo + k·w_φ/m, m = min(max_subarcs, ceil(w_φ / (π/2))), with the radius
/// increased by max|s|·(1 − cos(w_φ/(2m))) (the reference point's offset turns on a
/// circle of radius <= max|s| between neighbouring φ_k). Shared start point p kept
/// once. max_points() = 1 + (max_subarcs + 1)·4·(1 + L·max_subarcs).
class VehicleCircOmni final : public PointwiseOperation {
 public:
  /// Throws Error unless L >= 1 and max_subarcs >= 1.
  explicit VehicleCircOmni(int L, int max_subarcs = 1);

  /// "vehicle_circ_omni:<L>".
  JointKind motion_kind() const override { return JointKind::Vehicle; }
  bool sweeps_travel_direction() const override { return true; }
  std::string name() const override;
  int max_points() const override;
  PointSweep apply_point(const JointMotion& motion, const Vec3& p_child, Vec3* out) const override;
  std::optional<double> point_flops(const JointMotion& motion, const Vec3& p_child) const override;
  bool invert(JointMotion& m) const override { m = inverse_vehicle_motion(m); return true; }

  int segments() const { return L_; }
  int max_subarcs() const { return max_subarcs_; }

 private:
  int L_;
  int max_subarcs_;
};

}  // namespace kinsweep
