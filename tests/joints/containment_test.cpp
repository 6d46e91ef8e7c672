// The test-support distance (tests/support/containment.hpp) against the reference Wolfe
// of kinsweep/distance/reference_distance.hpp, on random and degenerate point sets.
#include <gtest/gtest.h>

#include <random>

#include "kinsweep/distance/reference_distance.hpp"
#include "support/containment.hpp"

namespace kinsweep {
namespace {

using testing::hull_distance;
using testing::random_direction;
using testing::uniform_real;

TEST(Containment, BracketHoldsAndMatchesReference) {
  std::mt19937_64 rng(7);
  int compared = 0;
  for (int t = 0; t < 1200; ++t) {
    const int n = 1 + t % 12;
    const int kind = t % 4;  // 0: generic, 1: coplanar, 2: collinear, 3: clustered
    std::vector<Vec3> pts;
    const Vec3 a = random_direction(rng), b = random_direction(rng);
    for (int i = 0; i < n; ++i) {
      Vec3 p = Vec3::Random();
      if (kind == 1) p = uniform_real(rng, -1, 1) * a + uniform_real(rng, -1, 1) * b;
      if (kind == 2) p = uniform_real(rng, -1, 1) * a;
      if (kind == 3) p = Vec3(0.3, -0.2, 0.5) + 1e-6 * Vec3::Random();
      pts.push_back(p);
    }
    const Vec3 x = (kind == 3 ? 2e-6 : 1.5) * Vec3::Random() + (kind == 3 ? pts[0] : Vec3::Zero());
    const testing::HullDistance d = hull_distance(pts, x);
    ASSERT_LE(d.lower, d.upper + 1e-15);
    const double ref = reference_point_hull_distance(pts, x).distance;
    const double scale = kind == 3 ? 1e-6 : 1.0;
    EXPECT_NEAR(d.upper, ref, 1e-9 * scale) << "set " << t;
    if (d.upper - d.lower <= 1e-12) {
      EXPECT_LE(d.lower, ref + 1e-12 * scale);
      EXPECT_GE(d.upper, ref - 1e-12 * scale);
      ++compared;
    }
  }
  EXPECT_GT(compared, 1150);
}

TEST(Containment, ExcessSign) {
  const std::vector<Vec3> seg{Vec3(0, 0, 0), Vec3(1, 0, 0)};
  const SschView capsule{seg, 0.5};
  EXPECT_NEAR(testing::ssch_excess(capsule, Vec3(0.5, 0.5, 0)), 0.0, 1e-15);
  EXPECT_NEAR(testing::ssch_excess(capsule, Vec3(0.5, 0.0, 0)), -0.5, 1e-15);
  EXPECT_NEAR(testing::ssch_excess(capsule, Vec3(2.0, 0.0, 0)), 0.5, 1e-15);
  testing::ContainmentStats st;
  st.check(capsule, Vec3(0.5, 0.5, 0), 1.0);
  st.check(capsule, Vec3(0.5, 0.0, 0), 1.0);
  st.check(capsule, Vec3(2.0, 0.0, 0), 1.0);
  EXPECT_EQ(st.samples, 3);
  EXPECT_EQ(st.violations, 1);
  EXPECT_EQ(st.hits, 2);  // the boundary sample and the outside one
}

}  // namespace
}  // namespace kinsweep
