// A tracked obstacle (a person from a people tracker, a forklift): an SSCH at capture
// with a velocity estimate and a bound on its error, swept over the time it may move
// before the robot stands still. Proof: docs/sensed-world.md#tracked-objects.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "kinsweep/core/types.hpp"
#include "kinsweep/geometry/ssch.hpp"

namespace kinsweep {

struct TrackedObject {
  std::string name;
  Ssch shape;                       ///< V(r; p_k) at capture, in the tracker's frame
  Vec3 velocity = Vec3::Zero();     ///< estimate u [m/s]; zero when only a bound is known
  /// Bound δ [m/s] on |v(t) − u| at every time t until the robot stands still: a
  /// speed bound alone (ISO 13855: 1.6 m/s walking, 2.0 m/s hands) is u = 0, δ = v_max.
  double velocity_error = 0.0;
};

/// Most points sweep_tracked() writes for `object`.
inline std::size_t swept_tracked_points(const TrackedObject& object) {
  return object.velocity.isZero(0.0) ? object.shape.points.size() : 2 * object.shape.points.size();
}

/// Everything `object` can occupy at times t ∈ [age, age + horizon] after capture,
/// for every velocity history with |v(t) − u| <= δ:
///   V(r + δ·(age + horizon); {p_k + u·age, p_k + u·(age + horizon)}).
/// Writes swept_tracked_points(object) points to `out` (which must hold them) and
/// returns the view. Never allocates. `age`, `horizon` >= 0 and finite, δ >= 0: the
/// caller validates (validate_tracked), so the cycle does not throw.
SschView sweep_tracked(const TrackedObject& object, double age, double horizon, std::span<Vec3> out);

/// Throws Error naming the object for non-finite points, velocity or radii, a
/// negative radius or velocity error, or an empty shape.
void validate_tracked(const TrackedObject& object);

}  // namespace kinsweep
