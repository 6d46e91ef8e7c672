// apply() must not allocate (it runs every cycle): counts global allocations around
// calls of every operation on inputs from every regime, including the fallbacks.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "kinsweep/joints/joint_operation.hpp"
#include "support/allocation_counter.hpp"
#include "support/operations.hpp"

namespace kinsweep {
namespace {

using testing::every_operation;
using testing::every_regime;

TEST(JointOperations, ApplyDoesNotAllocate) {
  const std::vector<JointOperationPtr> ops = every_operation();
  const std::vector<JointMotion> motions = every_regime();
  std::vector<Vec3> out(1000);
  const std::vector<Vec3> points{Vec3(0.3, -0.7, 0.2), Vec3::Zero(), Vec3(0, 0, 1.5), Vec3(2, 0, 0)};

  const long before = kinsweep::testing::allocations.load();
  long calls = 0;
  for (const JointOperationPtr& op : ops)
    for (const JointMotion& m : motions)
      for (const Vec3& p : points) {
        const PointSweep s = op->apply(m, p, out.data());
        calls += s.count > 0;
      }
  EXPECT_EQ(kinsweep::testing::allocations.load() - before, 0) << "allocations in " << calls << " apply() calls";
  // The counter sees allocations at all.
  const long probe = kinsweep::testing::allocations.load();
  std::vector<JointOperationPtr> copy = ops;
  EXPECT_GT(kinsweep::testing::allocations.load(), probe);
  EXPECT_EQ(calls, long(ops.size() * motions.size() * points.size()));
}

// The sweep's batch form plans each motion once for many bodies: its results must be
// apply_all()'s, bit for bit, task by task, and it must not allocate either.
TEST(JointOperations, ApplyBatchEqualsApplyAllAndDoesNotAllocate) {
  const std::vector<JointOperationPtr> ops = every_operation();
  const std::vector<JointMotion> motions = every_regime();
  const std::vector<Vec3> set_a{Vec3(0.3, -0.7, 0.2), Vec3::Zero()};
  const std::vector<Vec3> set_b{Vec3(0, 0, 1.5), Vec3(2, 0, 0), Vec3(-1, 0.5, 0.25)};
  std::vector<Vec3> expected(2000), batched(2000);
  long allocations = 0, compared = 0;
  for (const JointOperationPtr& op : ops)
    for (const JointMotion& m : motions) {
      const PointSweep ea = op->apply_all(m, set_a, expected.data());
      const PointSweep eb = op->apply_all(m, set_b, expected.data() + 1000);
      SweepTask tasks[2] = {{set_a, batched.data(), {}}, {set_b, batched.data() + 1000, {}}};
      const long before = kinsweep::testing::allocations.load();
      op->apply_batch(m, tasks);
      allocations += kinsweep::testing::allocations.load() - before;
      ASSERT_EQ(tasks[0].result.count, ea.count) << op->name();
      ASSERT_EQ(tasks[1].result.count, eb.count) << op->name();
      EXPECT_EQ(tasks[0].result.radius, ea.radius) << op->name();
      EXPECT_EQ(tasks[1].result.radius, eb.radius) << op->name();
      for (int i = 0; i < ea.count; ++i) EXPECT_EQ(batched[i], expected[i]) << op->name();
      for (int i = 0; i < eb.count; ++i) EXPECT_EQ(batched[1000 + i], expected[1000 + i]) << op->name();
      compared += ea.count + eb.count;
    }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(compared, 1000);
}

}  // namespace
}  // namespace kinsweep
