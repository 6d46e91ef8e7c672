#include "kinsweep/monitor/frame_poses.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "kinsweep/core/error.hpp"

namespace kinsweep {

std::vector<Isometry> frame_poses(const Model& model, const State& state) {
  const auto inputs = model.inputs();
  const auto joints = model.joints();
  const auto frames = model.frames();
  require(state.inputs.size() == inputs.size(),
          "state has " + std::to_string(state.inputs.size()) + " inputs, model '" + model.name() + "' has " +
              std::to_string(inputs.size()));

  // X(a, q) of every joint, the motion part of eq. (4). A Custom joint's is known only
  // from its operation (JointOperation::transform_at).
  std::vector<Isometry> X_joint_child(joints.size(), Isometry::Identity());
  std::vector<char> known(joints.size(), 1);
  for (std::size_t j = 0; j < joints.size(); ++j) known[j] = joints[j].kind != JointKind::Custom;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Input& input = inputs[i];
    const InputState& s = state.inputs[i];
    const std::string where = "state: input '" + input.name + "'";
    using M = InputState::Mode;
    if (input.kind == InputKind::OneDof) {
      double x = 0.0;
      if (s.mode == M::PositionVelocity) x = s.position;
      if (s.mode == M::Interval) x = s.interval.mid();
      require(std::isfinite(x), where + ": NaN or infinite position");
      for (int j : input.joints) {
        const Joint& joint = joints[static_cast<std::size_t>(j)];
        const double q = joint.multiplier * x + joint.offset;
        Isometry& X = X_joint_child[static_cast<std::size_t>(j)];
        if (const std::optional<Isometry> at = joint.op ? joint.op->transform_at(q) : std::nullopt) {
          X = *at;
          known[static_cast<std::size_t>(j)] = 1;
        } else if (joint.kind == JointKind::Revolute) {
          X = Eigen::AngleAxisd(q, joint.axis);
        } else if (joint.kind == JointKind::Prismatic) {
          X = Eigen::Translation3d(q * joint.axis);
        }
      }
      continue;
    }
    const bool pose = s.mode == M::Pose;
    Vec3 t = pose ? s.xyz : Vec3::Zero();
    Vec3 rpy = pose ? s.rpy : Vec3::Zero();
    if (input.kind == InputKind::Planar) t.z() = 0.0, rpy.x() = 0.0, rpy.y() = 0.0;
    require(t.allFinite() && rpy.allFinite(), where + ": NaN or infinite pose");
    for (int j : input.joints) {
      Isometry& X = X_joint_child[static_cast<std::size_t>(j)];
      if (joints[static_cast<std::size_t>(j)].kind == JointKind::Location) X = Eigen::Translation3d(t);
      if (joints[static_cast<std::size_t>(j)].kind == JointKind::Orientation) X.linear() = rotation_rpy(rpy);
    }
  }

  std::vector<Isometry> X_root_frame(frames.size(), Isometry::Identity());
  for (std::size_t f = 1; f < frames.size(); ++f) {
    const Joint& joint = joints[static_cast<std::size_t>(frames[f].parent_joint)];
    require(known[static_cast<std::size_t>(frames[f].parent_joint)] != 0, ErrorContext::of_joint(joint.name),
            "custom joint whose operation gives no transform_at(): its pose at a configuration is unknown");
    // Frames are created parent first, so the parent's pose is already known.
    X_root_frame[f] = X_root_frame[static_cast<std::size_t>(frames[f].parent)] * joint.X_parent_joint *
                      X_joint_child[static_cast<std::size_t>(frames[f].parent_joint)];
  }
  return X_root_frame;
}

}  // namespace kinsweep
