// Random trees of mixed joints against brute-force forward kinematics: every sampled
// configuration of every body point lies inside the body's swept volume in every
// frame on its way to the root (eq. (7)-(8) composed along the tree).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/joints/operation_factory.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/tree/workspace.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using namespace kinsweep::testing;

struct RandomTree {
  Model model;
  State state;
};

RandomTree make_tree(Rng& rng, int joints) {
  ModelBuilder b("world", "random");
  std::vector<std::string> frames{"world"};
  const char* revolute_ops[] = {"circ1", "circ2", "circn"};
  for (int i = 0; i < joints; ++i) {
    ModelBuilder::JointSpec spec;
    spec.name = "j" + std::to_string(i);
    spec.child = "f" + std::to_string(i);
    spec.parent = frames[rng() % frames.size()];
    spec.X_parent_joint.linear() = random_rotation(rng, M_PI);
    spec.X_parent_joint.translation() = Vec3(uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5), uniform(rng, -0.5, 0.5));
    spec.axis = random_unit(rng);
    const int kind = static_cast<int>(rng() % 8);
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
        op.type = (rng() % 2) ? "vehicle_x_omni" : "vehicle_circ_omni";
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
    b.add_body("b" + std::to_string(i), frames[rng() % frames.size()], s);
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
    }
  }
  return t;
}

TEST(RandomTree, EverySampledConfigurationLiesInsideEveryVolume) {
  Rng rng(20261213);
  long samples = 0, near_boundary = 0, checks_level1 = 0, near_level1 = 0;
  double worst = -1e9;
  const int per_level = scaled(200, 20);  // samples per volume; KINSWEEP_TEST_SCALE
  for (int trial = 0; trial < 60; ++trial) {
    RandomTree t = make_tree(rng, 2 + trial % 6);
    Workspace ws(t.model);
    const CycleResult r = run_cycle(t.model, t.state, ws);
    ASSERT_EQ(r.error, StateError::None) << describe_error(t.model, r);
    const auto joints = t.model.joints();
    for (int body = 0; body < static_cast<int>(t.model.bodies().size()); ++body) {
      const auto path = t.model.body_path(body);
      for (int level = 1; level < ws.levels(body); ++level) {
        const SschView v = ws.volume(body, level);
        for (int k = 0; k < per_level; ++k) {
          // Forward kinematics of one sampled motion from the body frame to path[level].
          std::vector<Isometry> config(joints.size(), Isometry::Identity());
          for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], ws.motions()[j]);
          const Vec3 p = forward(t.model, path, level, config, sample_body_point(rng, t.model.bodies()[body].shape));
          const double d = reference_point_hull_distance(v.points, p).distance;
          const double excess = d - v.radius;
          const double scale = 1.0 + v.radius;
          ASSERT_LE(excess, 1e-9 * scale) << "trial " << trial << " body " << body << " level " << level;
          worst = std::max(worst, excess);
          ++samples;
          if (excess > -0.02 * scale) ++near_boundary;
          if (level == 1) {
            ++checks_level1;
            if (excess > -0.01 * scale) ++near_level1;
          }
        }
      }
    }
  }
  std::printf("random trees: %ld samples, worst excess %.3e m, %.1f%% within 2%% of the boundary\n", samples,
              worst, 100.0 * near_boundary / samples);
  EXPECT_GE(samples, 400L * per_level);
  // Not vacuous: one-joint volumes are tight, so samples must reach their boundary.
  EXPECT_GT(near_level1, checks_level1 / 200);
}

}  // namespace
}  // namespace kinsweep
