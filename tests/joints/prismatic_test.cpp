// Prismatic operations Trans1, Trans2: known values and seeded Monte Carlo.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <memory>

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

// `random_rate`: the least share of random draws (not at an interval end) that must lie
// within the band of the volume's boundary, about half the measured share.
using MakePrismatic = std::function<JointOperationPtr(const Vec3& axis)>;

ContainmentStats prismatic_monte_carlo(const std::string& label, const MakePrismatic& make, std::uint64_t seed,
                                       double random_rate, bool expect_conservative = true, int draws = 2000) {
  std::mt19937_64 rng(seed);
  ContainmentStats st, random;
  for (int d = 0; d < draws; ++d) {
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
    const JointOperationPtr op = make(axis);
    const auto r = apply_checked(*op, prismatic_motion(lo, lo + width), p);
    const double scale = std::max({p.norm(), std::abs(lo), std::abs(lo + width), 1e-3});
    for (int i = 0; i < 50; ++i) {
      const double q = i == 0 ? lo : i == 1 ? lo + width : uniform_real(rng, lo, lo + width);
      st.check(r.view(), p + q * axis, scale);
      // Not at an end by construction, and drawn from intervals of non-zero width.
      if (i > 1 && width > 0) random.check(r.view(), p + q * axis, scale);
    }
  }
  std::printf("%s\n%s\n", st.summary(label).c_str(), random.summary(label + ", random draws").c_str());
  if (!expect_conservative) return st;
  EXPECT_GE(st.samples, 100000);
  EXPECT_EQ(st.violations, 0);
  // A slack radius or a longer segment would lower it.
  EXPECT_GE(random.hit_rate(), random_rate);
  return st;
}

// Measured: Trans1 (a ball around the segment's midpoint) 25.6 %; Trans2 (the segment
// itself, no radius) 100 %, every point of the motion lies on it.
TEST(PrismaticMonteCarlo, Trans1) {
  prismatic_monte_carlo("trans1", [](const Vec3& a) { return std::make_shared<Trans1>(a); }, 201, 0.15);
}
TEST(PrismaticMonteCarlo, Trans2) {
  prismatic_monte_carlo("trans2", [](const Vec3& a) { return std::make_shared<Trans2>(a); }, 202, 0.99);
}

// Negative controls: the harness finds samples outside a ball 1 % too small (Trans1) and
// a segment 1 % too short (Trans2).
TEST(PrismaticMonteCarlo, DetectsShrunkVolumes) {
  const ContainmentStats ball = prismatic_monte_carlo(
      "trans1 radius x 0.99, expected to fail",
      [](const Vec3& a) { return std::make_shared<testing::ScaledRadiusOperation>(std::make_shared<Trans1>(a), 0.99); },
      203, 0.0, false, 200);
  EXPECT_GT(ball.violations, 0);
  const ContainmentStats segment = prismatic_monte_carlo(
      "trans2 segment x 0.99, expected to fail",
      [](const Vec3& a) { return std::make_shared<testing::ShrunkHullOperation>(std::make_shared<Trans2>(a), 0.99); },
      204, 0.0, false, 200);
  EXPECT_GT(segment.violations, 0);
}

}  // namespace
}  // namespace kinsweep
