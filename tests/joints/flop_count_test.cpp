// Every built-in operation counts its own flops (JointOperation::flops, next to its code):
// a count for every regime, the fixed transform's 18 per point written where the type
// maps its points after the sweep, and a per-point part that is the same for every
// further copy of a point. The sweep sums them over its real calls (Workspace::count_flops).
#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "kinsweep/joints/pointwise_operation.hpp"
#include "support/operations.hpp"

namespace kinsweep {
namespace {

TEST(FlopCount, EveryBuiltInCountsEveryRegime) {
  const std::vector<Vec3> points = {Vec3(0.3, -0.2, 0.5), Vec3::Zero(), Vec3(0.0, 0.6, 0.8), Vec3(40.0, 3.0, -7.0)};
  Isometry X = Isometry::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Vec3(0.0, 0.6, 0.8)).toRotationMatrix();
  X.translation() = Vec3(0.1, -0.4, 0.9);
  int counted = 0;
  for (const JointOperationPtr& op : testing::every_operation()) {
    for (const JointMotion& m : testing::every_regime()) {
      for (const Vec3& p : points) {
        const std::span<const Vec3> one(&p, 1);
        const std::optional<double> joint = op->flops(m, nullptr, one), parent = op->flops(m, &X, one);
        ASSERT_TRUE(joint && parent) << op->name();
        EXPECT_GT(*joint, 0.0) << op->name();
        EXPECT_GE(*parent, *joint) << op->name();
        std::vector<Vec3> out(static_cast<std::size_t>(op->max_points()));
        const int written = op->apply(m, p, out.data()).count;
        if (dynamic_cast<const PointwiseOperation*>(op.get()))
          EXPECT_EQ(*parent - *joint, 18.0 * written) << op->name();
        // Per point, the same cost for every further copy; the plan and the batch's
        // radius once.
        const std::vector<Vec3> two(2, p), three(3, p);
        const double f1 = *op->flops(m, &X, one), f2 = *op->flops(m, &X, two), f3 = *op->flops(m, &X, three);
        EXPECT_DOUBLE_EQ(f3 - f2, f2 - f1) << op->name();
        EXPECT_GT(f2, f1) << op->name();
        ++counted;
      }
    }
  }
  EXPECT_GT(counted, 300);
}

// A user type that does not count reports nothing, and the sweep names it.
TEST(FlopCount, UserTypesWithoutACountReportNone) {
  const Vec3 p(1.0, 2.0, 3.0);
  EXPECT_FALSE(testing::StillOperation().flops(JointMotion{}, nullptr, std::span<const Vec3>(&p, 1)));
}

}  // namespace
}  // namespace kinsweep
