// Prismatic operations Trans1, Trans2: known values and seeded Monte Carlo.
#include <gtest/gtest.h>

#include <cstdio>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/prismatic.hpp"
#include "support/containment.hpp"

namespace kinsweep {
namespace {

using testing::apply_checked;
using testing::ContainmentStats;
using testing::log_uniform;
using testing::random_direction;
using testing::uniform_real;

JointMotion prismatic_motion(double lo, double hi) {
  JointMotion m;
  m.q = {lo, hi};
  return m;
}

TEST(Trans1, MidpointAndHalfWidth) {
  const auto r = apply_checked(Trans1(Vec3::UnitY()), prismatic_motion(-0.2, 0.6), Vec3(1, 2, 3));
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_NEAR((r.points[0] - Vec3(1, 2.2, 3)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(r.radius, 0.4, 1e-15);
}

TEST(Trans2, ExactSegmentAndZeroWidth) {
  const Trans2 op(Vec3::UnitX());
  const auto r = apply_checked(op, prismatic_motion(-1, 2), Vec3(0, 1, 0));
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points[0], Vec3(-1, 1, 0));
  EXPECT_EQ(r.points[1], Vec3(2, 1, 0));
  EXPECT_EQ(r.radius, 0.0);
  EXPECT_EQ(apply_checked(op, prismatic_motion(0.5, 0.5), Vec3(0, 1, 0)).points.size(), 1u);
}

TEST(Prismatic, RejectsInvalidAxis) {
  EXPECT_THROW((void)Trans1(Vec3::Zero()), Error);  // (void): not a declaration for clang
  EXPECT_THROW(Trans2(Vec3(1, 1, 0)), Error);
}

template <class Op>
void prismatic_monte_carlo(const std::string& label, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  ContainmentStats st;
  for (int d = 0; d < 2000; ++d) {
    const Vec3 axis = random_direction(rng);
    const Vec3 p = log_uniform(rng, -2, 1) * random_direction(rng);
    double lo = uniform_real(rng, -2, 2), width = uniform_real(rng, 0, 2);
    switch (d % 5) {
      case 1: width = 0; break;
      case 2: width = log_uniform(rng, -12, -3); break;
      case 3: lo = -uniform_real(rng, 100, 1000), width = uniform_real(rng, 0, 2000); break;
      case 4: lo = -width / 2; break;  // straddling 0
      default: break;
    }
    const Op op(axis);
    const auto r = apply_checked(op, prismatic_motion(lo, lo + width), p);
    const double scale = std::max({p.norm(), std::abs(lo), std::abs(lo + width), 1e-3});
    for (int i = 0; i < 50; ++i) {
      const double q = i == 0 ? lo : i == 1 ? lo + width : uniform_real(rng, lo, lo + width);
      st.check(r.view(), p + q * axis, scale);
    }
  }
  std::printf("%s\n", st.summary(label).c_str());
  EXPECT_GE(st.samples, 100000);
  EXPECT_EQ(st.violations, 0);
  EXPECT_GT(st.hits, 0);
}

TEST(PrismaticMonteCarlo, Trans1) { prismatic_monte_carlo<Trans1>("trans1", 201); }
TEST(PrismaticMonteCarlo, Trans2) { prismatic_monte_carlo<Trans2>("trans2", 202); }

}  // namespace
}  // namespace kinsweep
