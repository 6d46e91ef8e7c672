#include "support/random_tree.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "kinsweep/joints/operation_registry.hpp"
#include "support/random_state.hpp"

namespace kinsweep::testing {

RandomTree make_tree(Rng& rng, int joints, bool mobile) {
  ModelBuilder b("world", "random");
  std::vector<std::string> frames{"world"};
  const char* revolute_ops[] = {"circ1", "circ2", "circn"};
  const int base_joints = mobile ? 3 : 0;
  for (int i = 0; i < base_joints + joints; ++i) {
    ModelBuilder::JointSpec spec;
    spec.name = "j" + std::to_string(i);
    spec.child = "f" + std::to_string(i);
    spec.parent = i < base_joints ? frames.back() : frames[(mobile ? base_joints : 0) + rng() % (frames.size() - (mobile ? base_joints : 0))];
    spec.X_parent_joint.linear() = random_rotation(rng, M_PI);
    spec.X_parent_joint.translation() = Vec3(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5));
    spec.axis = random_unit(rng);
    int kind = static_cast<int>(rng() % 8);
    if (i < base_joints) kind = 4 + i;  // location, orientation, vehicle
    OperationSpec op;
    InputKind input = InputKind::OneDof;
    switch (kind) {
      case 0: case 1: case 2:
        spec.kind = JointKind::Revolute;
        op.type = revolute_ops[rng() % 3];
        op.n = 3 + static_cast<int>(rng() % 3);
        break;
      case 3:
        spec.kind = JointKind::Prismatic;
        op.type = (rng() % 2) ? "trans1" : "trans2";
        break;
      case 4:
        spec.kind = JointKind::Location;
        op.type = "trans3d1";
        input = InputKind::Floating;
        break;
      case 5:
        spec.kind = JointKind::Orientation;
        op.type = (rng() % 2) ? "rot3d1" : "rot3d4";
        input = InputKind::Floating;
        break;
      case 6:
        spec.kind = JointKind::Vehicle;
        op.type = mobile ? ((rng() % 2) ? "vehicle_circ" : "vehicle_circ_omni")
                         : ((rng() % 2) ? "vehicle_x_omni" : "vehicle_circ_omni");
        op.L = 1 + static_cast<int>(rng() % 3);
        input = InputKind::Planar;
        break;
      default:
        spec.kind = JointKind::Fixed;
        break;
    }
    if (spec.kind != JointKind::Fixed) spec.op = make_operation(op, spec.axis, std::nullopt);
    b.add_joint(spec);
    if (spec.kind != JointKind::Fixed) b.add_input(spec.name, input, {{spec.name}});
    frames.push_back(spec.child);
  }
  for (int i = 0; i < joints + 1; ++i) {
    Ssch s;
    const int n = 1 + static_cast<int>(rng() % 5);
    for (int k = 0; k < n; ++k) s.points.emplace_back(uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2), uniform(rng, -0.2, 0.2));
    s.radius = (rng() % 3) ? uniform(rng, 0, 0.05) : 0.0;
    b.add_body("b" + std::to_string(i), frames[(mobile ? base_joints + 1 : 0) + rng() % (frames.size() - (mobile ? base_joints + 1 : 0))], s);
  }
  for (int i = 0; mobile && i < 1 + static_cast<int>(rng() % 3); ++i) {
    std::string frame = "world";
    if (rng() % 2) {
      ModelBuilder::JointSpec spec;
      spec.name = "obstacle_mount" + std::to_string(i);
      spec.child = frame = "mount" + std::to_string(i);
      spec.parent = "world";
      spec.kind = JointKind::Fixed;
      spec.X_parent_joint.linear() = random_rotation(rng, M_PI);
      spec.X_parent_joint.translation() = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
      b.add_joint(spec);
    }
    Ssch s;
    const Vec3 c(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    for (int k = 0; k < 1 + static_cast<int>(rng() % 8); ++k) s.points.push_back(c + Vec3(uniform(rng, -0.4, 0.4), uniform(rng, -0.4, 0.4), uniform(rng, -0.4, 0.4)));
    s.radius = (rng() % 2) ? uniform(rng, 0, 0.05) : 0.0;
    b.add_body("obstacle" + std::to_string(i), frame, s);
  }
  RandomTree t{b.build(), {}};
  t.state = State::null(t.model);
  for (std::size_t i = 0; i < t.model.inputs().size(); ++i) {
    InputState& s = t.state.inputs[i];
    const Joint& j = t.model.joints()[t.model.inputs()[i].joints[0]];
    if (j.kind == JointKind::Revolute || j.kind == JointKind::Prismatic) {
      s.mode = InputState::Mode::Interval;
      const double lo = uniform(rng, -2, 2);
      const double width = (rng() % 5 == 0) ? 0.0 : uniform(rng, 0, j.kind == JointKind::Revolute ? 1.5 : 0.3);
      s.interval = {lo, lo + width};
    } else {
      s.mode = InputState::Mode::Pose;
      s.xyz = Vec3(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3));
      s.rpy = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
      s.position_error = uniform(rng, 0, 0.05);
      s.angle_error = uniform(rng, 0, 0.2);
      const double s0 = uniform(rng, -0.5, 0.5), a0 = uniform(rng, -0.4, 0.4);
      s.s = {s0, s0 + uniform(rng, 0, 0.2)};
      s.alpha = {a0, a0 + uniform(rng, 0, 0.2)};
      const double phi = uniform(rng, -M_PI, M_PI);
      s.phi = (rng() % 2) ? Interval{phi, phi} : Interval{phi, phi + uniform(rng, 0, 0.3)};
      // Sideways travel only where the vehicle's operation sweeps it (the cycle refuses it
      // elsewhere); drawn anyway, so the draws after it stay as they were.
      s.phi = swept_travel(t.model, t.model.inputs()[i], s.phi);
    }
  }
  return t;
}

Isometry X_root(const Model& model, int frame, std::span<const Isometry> config) {
  Isometry X = Isometry::Identity();
  for (int f = frame; model.frames()[f].parent_joint >= 0; f = model.frames()[f].parent) {
    const int j = model.frames()[f].parent_joint;
    X = model.joints()[j].X_parent_joint * (config[j] * X);
  }
  return X;
}

Ssch placed(const Model& model, int body, std::span<const Isometry> config) {
  const Body& b = model.bodies()[body];
  const Isometry X = X_root(model, b.frame, config);
  Ssch s{{}, b.shape.radius};
  for (const Vec3& p : b.shape.points) s.points.push_back(X * p);
  return s;
}

}  // namespace kinsweep::testing
