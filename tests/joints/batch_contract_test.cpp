// The sweep calls an operation's sweep_batch() with the fixed transform; the
// containment tests of tests/joints prove apply(), its form for one point in the joint
// frame, where a planned type may fold the transform differently. This holds every built-in operation
// to the contract that joins them: the batch in the parent frame writes, task by task,
// the points of apply() on each input point mapped by X_parent_joint, and the largest of
// their radii, equal up to rounding (docs/architecture.md#the-joint-types).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "support/containment.hpp"
#include "support/operations.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

constexpr double kPi = std::numbers::pi;
// Equal up to rounding: under the 16 ulps of the point's scale that the operations add to
// their radii for rounding (measured: 4.6e-16 for the points, radii bit for bit).
constexpr double kTolerance = 1e-14;
using testing::log_uniform;
using testing::random_direction;
using testing::random_rotation;
using testing::uniform_real;

// An interval width from every regime: zero, vanishing, moderate, about π, past 2π.
double random_width(std::mt19937_64& rng) {
  switch (std::uniform_int_distribution<int>(0, 5)(rng)) {
    case 0: return 0.0;
    case 1: return log_uniform(rng, -12, -4);
    case 2: return kPi + uniform_real(rng, -1e-9, 1e-9);
    case 3: return uniform_real(rng, 2 * kPi, 30.0);
    default: return uniform_real(rng, 0.0, 2.5);
  }
}

JointMotion random_motion(std::mt19937_64& rng) {
  JointMotion m;
  const double lo = uniform_real(rng, -4.0, 4.0);
  m.q = {lo, lo + random_width(rng)};
  const double s = random_width(rng);
  const double back = uniform_real(rng, 0.0, 1.0) < 0.3 ? -uniform_real(rng, 0.0, 1.0) * s : 0.0;
  m.s = {back, s};
  const double a = uniform_real(rng, -1.0, 1.0) * random_width(rng);
  m.alpha = {std::min(0.0, a), std::max(0.0, a)};
  const double phi = uniform_real(rng, -kPi, kPi);
  m.phi = {phi, phi + 0.5 * random_width(rng)};
  m.rotation = random_rotation(rng);
  m.angle_error = random_width(rng);
  m.translation = uniform_real(rng, 0.0, 2.0) * random_direction(rng);
  m.position_error = 0.1 * random_width(rng);
  return m;
}

// Input points: general, on and within 1e-9 of the axes, at the origin, far.
Vec3 random_point(std::mt19937_64& rng) {
  switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
    case 0: return Vec3::Zero();
    case 1: return uniform_real(rng, -2.0, 2.0) * Vec3(0, 0.6, 0.8) + 1e-9 * random_direction(rng);
    case 2: return uniform_real(rng, -2.0, 2.0) * Vec3::UnitX();
    case 3: return uniform_real(rng, 5.0, 50.0) * random_direction(rng);
    default: return uniform_real(rng, 0.0, 2.0) * random_direction(rng);
  }
}

TEST(JointOperations, BatchInParentEqualsPointwiseApply) {
  std::mt19937_64 rng(13);
  std::vector<JointMotion> motions = testing::every_regime();
  const int random_motions = testing::scaled(400, 50);
  for (int i = 0; i < random_motions; ++i) motions.push_back(random_motion(rng));

  constexpr int kTasks = 3, kMaxPoints = 6, kSlot = 4096;
  std::vector<Vec3> inputs(kTasks * kMaxPoints), batched(kTasks * kSlot), expected(kSlot), one(kSlot);
  long compared = 0;
  double worst_point = 0.0, worst_radius = 0.0;
  for (const JointOperationPtr& op : testing::every_operation()) {
    for (const JointMotion& m : motions) {
      Isometry X_parent_joint = Isometry::Identity();
      X_parent_joint.linear() = random_rotation(rng);
      X_parent_joint.translation() = uniform_real(rng, 0.0, 3.0) * random_direction(rng);
      SweepTask tasks[kTasks];
      for (int t = 0; t < kTasks; ++t) {
        const int n = std::uniform_int_distribution<int>(1, kMaxPoints)(rng);
        for (int k = 0; k < n; ++k) inputs[t * kMaxPoints + k] = random_point(rng);
        tasks[t] = {std::span<const Vec3>(&inputs[t * kMaxPoints], n), &batched[t * kSlot], {}};
      }
      op->sweep_batch(m, &X_parent_joint, tasks);
      for (const SweepTask& task : tasks) {
        int count = 0;
        double radius = 0.0, scale = 1.0;
        for (const Vec3& p : task.in) {
          const PointSweep r = op->apply(m, p, one.data());
          ASSERT_LE(r.count, op->max_points()) << op->name();
          for (int l = 0; l < r.count; ++l) {
            expected[count + l] = X_parent_joint * one[l];
            scale = std::max(scale, expected[count + l].norm());
          }
          count += r.count;
          radius = std::max(radius, r.radius);
          scale = std::max(scale, p.norm() + X_parent_joint.translation().norm());
        }
        ASSERT_EQ(task.result.count, count) << op->name();
        const double dr = std::abs(task.result.radius - radius);
        worst_radius = std::max(worst_radius, dr / scale);
        EXPECT_LE(dr, kTolerance * scale) << op->name() << " radius " << task.result.radius << " vs " << radius;
        for (int l = 0; l < count; ++l) {
          const double dp = (task.out[l] - expected[l]).norm();
          worst_point = std::max(worst_point, dp / scale);
          EXPECT_LE(dp, kTolerance * scale) << op->name() << " point " << l;
        }
        compared += count;
      }
    }
  }
  std::printf("compared %ld points; worst |batch - apply| / scale: point %.1e, radius %.1e\n", compared,
              worst_point, worst_radius);
  EXPECT_GT(compared, 10000);
}

// transform_at(q), which places the child in frame poses, is the motion apply() covers:
// X(q)·p lies in the volume of every interval holding q, the point interval included.
TEST(JointOperations, TransformAtIsTheMotionApplyCovers) {
  std::mt19937_64 rng(17);
  std::vector<Vec3> out(4096);
  int with_transform = 0;
  long checked = 0;
  double worst = -1.0;
  for (const JointOperationPtr& op : testing::every_operation()) {
    const bool one_coordinate = op->motion_kind() == JointKind::Revolute || op->motion_kind() == JointKind::Prismatic;
    ASSERT_EQ(op->transform_at(0.3).has_value(), one_coordinate) << op->name();
    if (!one_coordinate) continue;
    ++with_transform;
    for (int k = 0; k < testing::scaled(2000, 100); ++k) {
      const double q = uniform_real(rng, -6.0, 6.0);
      const double w = k % 2 == 0 ? 0.0 : uniform_real(rng, 0.0, 1.0);
      JointMotion m;
      m.q = {q - uniform_real(rng, 0.0, 1.0) * w, q + w};
      const Vec3 p = random_point(rng);
      const PointSweep r = op->apply(m, p, out.data());
      const Vec3 x = *op->transform_at(q) * p;
      const double excess = testing::ssch_excess(SschView{std::span<const Vec3>(out.data(), r.count), r.radius}, x);
      worst = std::max(worst, excess / (1.0 + p.norm()));
      ASSERT_LE(excess, 1e-12 * (1.0 + p.norm())) << op->name() << " q " << q;
      ++checked;
    }
  }
  std::printf("transform_at: %d operations, %ld points, worst excess / scale %.1e\n", with_transform, checked, worst);
  EXPECT_EQ(with_transform, 6);  // circ1, circ2, circn, circn:8, trans1, trans2
}

}  // namespace
}  // namespace kinsweep
