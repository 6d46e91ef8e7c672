// Primitive SSCHs: boxes and spheres are exact; cylinders are conservative (every
// sampled cylinder point inside, exact reference distances) and tight (they touch).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/geometry/primitives.hpp"
#include "kinsweep/distance/reference_distance.hpp"

namespace kinsweep {
namespace {

/// d(x, conv(points)) - r with the library's exact reference distance (Wolfe, long double).
double excess(const Ssch& s, const Vec3& x) {
  return reference_point_hull_distance(s.points, x).distance - s.radius;
}

TEST(Primitives, BoxIsItsEightCorners) {
  const Ssch s = box_ssch(Vec3(0.2, 0.4, 0.6));
  ASSERT_EQ(s.points.size(), 8u);
  EXPECT_EQ(s.radius, 0.0);
  for (const Vec3& p : s.points) EXPECT_EQ(p.cwiseAbs(), Vec3(0.1, 0.2, 0.3));
  for (int i = 0; i < 8; ++i)
    for (int k = i + 1; k < 8; ++k) EXPECT_NE(s.points[i], s.points[k]);
  // A flat box keeps 4 distinct corners; a zero box one point.
  EXPECT_EQ(box_ssch(Vec3(1, 1, 0)).points.size(), 4u);
  EXPECT_EQ(box_ssch(Vec3::Zero()).points.size(), 1u);
  EXPECT_THROW(box_ssch(Vec3(1, -1, 1)), Error);
  EXPECT_THROW(box_ssch(Vec3(1, NAN, 1)), Error);
}

TEST(Primitives, SphereIsOnePointAndItsRadius) {
  const Ssch s = sphere_ssch(0.25);
  ASSERT_EQ(s.points.size(), 1u);
  EXPECT_EQ(s.points[0], Vec3::Zero());
  EXPECT_EQ(s.radius, 0.25);
  EXPECT_THROW(sphere_ssch(-0.1), Error);
  EXPECT_THROW(sphere_ssch(INFINITY), Error);
}

/// A point of the cylinder (R, h): half uniform in the volume, half on its surface
/// (side, end faces and, often, the rim where the covers are tightest).
Vec3 sample_cylinder(std::mt19937_64& rng, double R, double h) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double theta = 2.0 * std::numbers::pi * u(rng);
  double rho = R * std::sqrt(u(rng));
  double z = h * (u(rng) - 0.5);
  switch (static_cast<int>(u(rng) * 4.0)) {
    case 0: break;                                    // volume
    case 1: rho = R; break;                           // side
    case 2: z = u(rng) < 0.5 ? -h / 2 : h / 2; break;  // end face
    default:                                          // rim
      rho = R;
      z = u(rng) < 0.5 ? -h / 2 : h / 2;
  }
  return {rho * std::cos(theta), rho * std::sin(theta), z};
}

struct CylinderCase {
  double R, h;
  CylinderOptions options;
};

TEST(Primitives, CylinderCoversEverySampledPoint) {
  std::mt19937_64 rng(20240611);
  const std::vector<CylinderCase> cases = {
      {0.08, 0.06, {CylinderOptions::Kind::Prism, 8}},   {0.065, 0.22, {CylinderOptions::Kind::Prism, 8}},
      {1.0, 0.01, {CylinderOptions::Kind::Prism, 3}},    {0.01, 2.0, {CylinderOptions::Kind::Prism, 16}},
      {0.3, 0.5, {CylinderOptions::Kind::Prism, 64}},    {0.065, 0.22, {CylinderOptions::Kind::Capsule, 8}},
      {0.5, 0.0, {CylinderOptions::Kind::Capsule, 8}},   {0.5, 0.0, {CylinderOptions::Kind::Prism, 5}},
  };
  std::int64_t samples = 0, on_surface = 0, outside = 0;
  double worst = -1e300;  // largest excess / R
  for (const CylinderCase& c : cases) {
    const Ssch s = cylinder_ssch(c.R, c.h, c.options);
    for (int i = 0; i < 20'000; ++i) {
      const Vec3 x = sample_cylinder(rng, c.R, c.h);
      const double e = excess(s, x) / c.R;
      worst = std::max(worst, e);
      if (e > 1e-12) ++outside;
      const bool surface = std::abs(x.head<2>().norm() - c.R) <= 1e-12 * c.R || std::abs(std::abs(x.z()) - c.h / 2) == 0.0;
      on_surface += surface ? 1 : 0;
      ++samples;
    }
  }
  std::printf("[ cylinder ] %lld samples (%lld on the surface), %lld outside, worst excess %.3g·R\n",
              static_cast<long long>(samples), static_cast<long long>(on_surface), static_cast<long long>(outside),
              worst);
  EXPECT_EQ(outside, 0);
  EXPECT_GE(samples, 100'000);
  EXPECT_GT(on_surface, samples / 2);  // the samples do test the boundary
}

TEST(Primitives, PrismTouchesTheCylinderAndItsGapIsAsStated) {
  const double R = 0.1, h = 0.3;
  for (int k : {3, 4, 8, 16}) {
    const Ssch s = cylinder_ssch(R, h, {CylinderOptions::Kind::Prism, k});
    ASSERT_EQ(s.points.size(), static_cast<std::size_t>(2 * k));
    EXPECT_EQ(s.radius, 0.0);
    // Side: at the middle of each k-gon edge the prism touches the cylinder; 1e-9·R
    // further out is outside.
    for (int i = 0; i < k; ++i) {
      const double theta = (i + 0.5) * 2.0 * std::numbers::pi / k;
      const Vec3 dir(std::cos(theta), std::sin(theta), 0.0);
      EXPECT_LE(excess(s, R * dir + Vec3(0, 0, 0.3 * h)), 1e-12) << k;
      EXPECT_GT(excess(s, R * (1 + 1e-9) * dir), 0.0) << k;
    }
    // Ends: the end faces lie in z = ±h/2.
    EXPECT_GT(excess(s, Vec3(0, 0, h / 2 * (1 + 1e-9))), 0.0);
    EXPECT_GT(excess(s, Vec3(0, 0, -h / 2 * (1 + 1e-9))), 0.0);
    // Largest gap: the corner, R·(1/cos(π/k) − 1) beyond the cylinder.
    const double gap = R * (1.0 / std::cos(std::numbers::pi / k) - 1.0);
    double worst = 0.0;
    for (const Vec3& p : s.points) worst = std::max(worst, p.head<2>().norm() - R);
    EXPECT_NEAR(worst, gap, 1e-14 + 1e-12 * R) << k;
  }
}

TEST(Primitives, CapsuleTouchesTheSide) {
  const double R = 0.1, h = 0.3;
  const Ssch s = cylinder_ssch(R, h, {CylinderOptions::Kind::Capsule, 8});
  ASSERT_EQ(s.points.size(), 2u);
  EXPECT_EQ(s.radius, R);
  EXPECT_LE(excess(s, Vec3(R, 0, h / 2)), 1e-15);
  EXPECT_GT(excess(s, Vec3(R * (1 + 1e-9), 0, 0)), 0.0);
}

TEST(Primitives, CylinderRejectsBadInput) {
  EXPECT_THROW(cylinder_ssch(-1, 1), Error);
  EXPECT_THROW(cylinder_ssch(1, NAN), Error);
  EXPECT_THROW(cylinder_ssch(1, 1, {CylinderOptions::Kind::Prism, 2}), Error);
}

}  // namespace
}  // namespace kinsweep
