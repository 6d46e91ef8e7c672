// The motion set Q of one abstract joint for one cycle (Sec. III-A, eq. (4)).
#pragma once

#include <cmath>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

/// How far a vehicle's true path may stray from eq. (21)'s arcs when (v, ω) may change
/// during the latency (VehicleBraking::latency_*_acceleration): every point p of the
/// vehicle (or, lifted, of its parent frame) stays within at(p) = path + heading·ρ(p) of
/// where such an arc takes it, ρ(p) its distance from the z axis. Both 0 for the paper's
/// motion. docs/braking.md#latency-acceleration-of-a-vehicle.
struct PathDeviation {
  double path = 0.0;     ///< [m]
  double heading = 0.0;  ///< [rad]

  double at(const Vec3& p) const { return heading == 0.0 ? path : path + heading * std::hypot(p.x(), p.y()); }
  /// The flops of at(): none, the radius's one add, or hypot (2) and a multiply-add.
  double flops() const { return heading != 0.0 ? 4.0 : path != 0.0 ? 1.0 : 0.0; }
};

/// What a joint may do during one cycle. Each operation reads only the fields of
/// its kind; the others keep their defaults. All values are finite (the monitor
/// validates them before any operation runs).
struct JointMotion {
  /// Revolute [rad] or prismatic [m]: the joint coordinate stays in q (lo <= hi).
  Interval q;

  /// Location joint (Trans3D): nominal translation t of the child in the joint
  /// frame, and the radius Δ [m] of the ball the true translation lies in.
  Vec3 translation = Vec3::Zero();
  double position_error = 0.0;

  /// Orientation joint (Rot3D): nominal rotation R of the child in the joint frame,
  /// and the bound β [rad] on the angle between nominal and true orientation.
  Mat3 rotation = Mat3::Identity();
  double angle_error = 0.0;

  /// Vehicle joint: signed braking arc length s [m] in [s.lo, s.hi] and heading
  /// change α [rad] in [alpha.lo, alpha.hi]; the motion is eq. (21):
  /// {X_veh(λ s', λ α') : λ ∈ [0,1], s' ∈ s, α' ∈ alpha}.
  Interval s;
  Interval alpha;
  /// Omnidirectional vehicles: direction φ [rad] of travel relative to the
  /// vehicle's x axis, in [phi.lo, phi.hi] (eq. (23)). Ignored by the
  /// non-omnidirectional operations.
  Interval phi;
  /// Vehicle joint: the part λ ∈ [fraction.lo, fraction.hi] ⊆ [0, 1] of eq. (21)'s
  /// arcs. The operations sweep the whole arcs, which contain every part;
  /// vehicle_arc_part() (joints/vehicle.hpp) turns a part into a motion they sweep
  /// exactly. Only the subdivision of a stopping pair sets it.
  Interval fraction{0.0, 1.0};
  /// Vehicle joint: how far the true path strays from the arcs above
  /// (VehicleBrakingIntervals::deviation). The operations add deviation.at(p) to their
  /// radius.
  PathDeviation deviation;
};

// The motion sets of the inverse transforms, {X(q)^-1 : q ∈ Q}, for the joint kinds
// whose inverse set has the same form (docs/realtime.md#lifted-pairs).

/// Revolute and prismatic: X(q)^-1 = X(−q).
inline JointMotion inverse_axis_motion(JointMotion m) {
  m.q = {-m.q.hi, -m.q.lo};
  return m;
}
/// Location: translation −t' for every t' in the ball about t, i.e. the ball about −t.
inline JointMotion inverse_location_motion(JointMotion m) {
  m.translation = -m.translation;
  return m;
}
/// Orientation: the angle metric is bi-invariant, so the inverses of the rotations
/// within β of R are the rotations within β of Rᵀ.
inline JointMotion inverse_orientation_motion(JointMotion m) {
  m.rotation.transposeInPlace();
  return m;
}
/// Vehicle (eq. (21), (23)): X_veh(s, α)^-1 = X_veh(−s, −α) (the same arc driven
/// back), and X_veh+(φ, s, α)^-1 = X_veh+(φ, −s, −α).
inline JointMotion inverse_vehicle_motion(JointMotion m) {
  m.s = {-m.s.hi, -m.s.lo};
  m.alpha = {-m.alpha.hi, -m.alpha.lo};
  return m;
}

}  // namespace kinsweep
