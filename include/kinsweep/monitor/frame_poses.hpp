// Forward kinematics at one configuration: where every frame of the tree is. Used to map
// sensed points into their check frame at the capture configuration (docs/sensed-world.md),
// for drawing, and for camera calibration (labels given in link frames).
#pragma once

#include <vector>

#include "kinsweep/core/types.hpp"
#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"

namespace kinsweep {

/// X_root_frame of every frame of `model`, indexed like Model::frames(), at the configuration
/// the state is at, with no motion: a 1-DOF input at its `position` (PositionVelocity mode) or
/// its interval midpoint (Interval mode), mimic joints by multiplier and offset; planar and
/// floating inputs at their pose (vehicle joints at the braking start); Null inputs at 0.
/// Throws Error naming the input for a state of the wrong size or with NaN/infinite values,
/// and naming the joint for a Custom joint (its motion is unknown to the tree).
std::vector<Isometry> frame_poses(const Model& model, const State& state);

}  // namespace kinsweep
