// The measured state of one cycle, one entry per model input (Model::inputs()).
// The file form is STATE.json, docs/state-file.md.
#pragma once

#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep {

class Model;

/// State of one input. Which fields are read depends on `mode` and the input kind.
struct InputState {
  enum class Mode {
    Null,              ///< at its null configuration (coordinate 0), no motion
    Interval,          ///< 1-DOF: explicit coordinate interval
    PositionVelocity,  ///< 1-DOF: interval from braking model (Input::braking)
    Pose               ///< planar / floating: pose, errors and braking motion
  };
  Mode mode = Mode::Null;

  // 1-DOF
  Interval interval;
  double position = 0.0;
  double velocity = 0.0;

  // Planar (pose = [x, y, yaw]) and floating (xyz + rpy) inputs.
  Vec3 xyz = Vec3::Zero();
  Vec3 rpy = Vec3::Zero();
  double position_error = 0.0;  ///< Trans3D ball radius Δ [m]
  double angle_error = 0.0;     ///< Rot3D bound β [rad]
  // Planar braking motion: either explicit s/alpha intervals, or (v, ω) with the
  // input's VehicleBraking.
  bool from_velocity = false;
  Interval s;
  Interval alpha;
  double linear_velocity = 0.0;
  double angular_velocity = 0.0;
  Interval phi;  ///< omnidirectional travel direction (fixed: lo == hi)
};

struct State {
  std::vector<InputState> inputs;  ///< size Model::inputs().size()

  /// All inputs at Null.
  static State null(const Model& model);
};

}  // namespace kinsweep
