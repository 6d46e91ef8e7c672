// Revolute intervals far from 0 (regression, found by the soak test): with lo = -1.25e17
// the sub-arc angles lo + π rounded to lo, so the "full circle" was one half circle
// twice. Every operation must cover every sampled rotation of such intervals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "kinsweep/joints/revolute.hpp"
#include "support/containment.hpp"

namespace kinsweep {
namespace {

TEST(RevoluteFarInterval, CoversEveryRotation) {
  const Vec3 axis = Vec3(0.3, -0.2, 0.9).normalized();
  const Circ1 circ1(axis, 2);
  const Circ2 circ2(axis, 2);
  const CircN circn(axis, 5, 2);
  const Interval intervals[] = {{-1.25e17, -2.9}, {2.9, 1.25e17}, {1e15, 1e15 + 1.5}, {-1e15 - 2.5, -1e15},
                                {1e9, 1e9 + 3.5},  {-7e5, -7e5 + 0.4}, {4e16, 4e16}};
  std::mt19937_64 rng(20261213);
  testing::ContainmentStats stats;
  for (const JointOperation* op : {static_cast<const JointOperation*>(&circ1), static_cast<const JointOperation*>(&circ2),
                                   static_cast<const JointOperation*>(&circn)}) {
    for (const Interval& q : intervals) {
      JointMotion m;
      m.q = q;
      const Vec3 p(0.4, 0.1, -0.3);
      const testing::SweepResult r = testing::apply_checked(*op, m, p);
      for (int k = 0; k < 400; ++k) {
        // Rotation angles of the interval; the ends a quarter of the time.
        const double u = std::uniform_real_distribution<double>(0, 1)(rng);
        const double angle = (k % 4 == 0) ? ((k % 8 == 0) ? q.lo : q.hi) : q.lo + u * (q.hi - q.lo);
        stats.check(r.view(), testing::axis_angle(axis, angle) * p, p.norm());
      }
    }
  }
  EXPECT_EQ(stats.violations, 0) << stats.summary("far intervals");
  EXPECT_GT(stats.hits, 0) << "no sample near the boundary: " << stats.summary("far intervals");
}

}  // namespace
}  // namespace kinsweep
