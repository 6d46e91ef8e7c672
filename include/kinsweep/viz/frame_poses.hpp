// Forward kinematics at one configuration: moved to the monitor layer
// (kinsweep/monitor/frame_poses.hpp), which maps sensed points with it; kept here so the
// drawing and calibration code reads it as viz::frame_poses.
#pragma once

#include "kinsweep/monitor/frame_poses.hpp"

namespace kinsweep::viz {

using kinsweep::frame_poses;

}  // namespace kinsweep::viz
