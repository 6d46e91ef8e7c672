// reduce_points: every dropped point lies within the radius growth of the kept hull.
#include <gtest/gtest.h>

#include <random>

#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/geometry/point_reduction.hpp"

namespace kinsweep {
namespace {

TEST(PointReduction, ConservativeOnRandomClouds) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(0, 1);
  long checks = 0;
  double worst = -1.0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t cap = 4 + rng() % 40;
    const std::size_t count = 1 + rng() % 200;
    std::vector<Vec3> pts;
    const Vec3 offset = (trial % 3 == 0 ? 100.0 : 1.0) * Vec3(n(rng), n(rng), n(rng));
    const int kind = trial % 4;  // blob, clusters (as Circ2 makes), flat, line
    for (std::size_t i = 0; i < count; ++i) {
      Vec3 p(n(rng), n(rng), n(rng));
      if (kind == 1) p = Vec3(double(i % 5), double(i % 7), 0.0) + 0.01 * p;
      if (kind == 2) p.z() = 0.0;
      if (kind == 3) p = Vec3(u(rng), 2 * u(rng), 0) * 0.0 + u(rng) * Vec3(1, 2, 3);
      pts.push_back(offset + p);
    }
    const std::vector<Vec3> original = pts;
    const auto dirs = reduction_directions(cap);
    std::vector<unsigned char> flags(count);
    double e = -1;
    const std::size_t kept = reduce_points(pts.data(), count, dirs, flags.data(), &e);
    ASSERT_LE(kept, std::max(cap, std::size_t(0)) < count ? cap : count);
    ASSERT_GE(e, 0.0);
    const std::span<const Vec3> hull(pts.data(), kept);
    for (const Vec3& p : original) {
      const double d = reference_point_hull_distance(hull, p).distance;
      ASSERT_LE(d, e + 1e-12 * (1 + offset.norm())) << "trial " << trial;
      worst = std::max(worst, d - e);
      ++checks;
    }
  }
  std::printf("point reduction: %ld points checked, worst d - e = %.3e\n", checks, worst);
}

TEST(PointReduction, NoReductionBelowTheCap) {
  std::vector<Vec3> pts{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const auto dirs = reduction_directions(8);
  std::vector<unsigned char> flags(3);
  double e = 1;
  EXPECT_EQ(reduce_points(pts.data(), 3, dirs, flags.data(), &e), 3u);
  EXPECT_EQ(e, 0.0);
}

}  // namespace
}  // namespace kinsweep
