// The cloud filters: counts, order, the region box, the ground plane, and a Monte-Carlo
// proof of the self filter's two-sided contract against an exact point-to-hull
// reference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cloud_test_support.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/sensing/cloud_filter.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using testing::sensing::random_body;
using testing::sensing::Rng;
using testing::sensing::uni;
using testing::sensing::uni_vec;
using testing::sensing::unit;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(CloudFilter, DropsAndCountsNonFiniteKeepingTheOrder) {
  std::vector<Vec3> in{Vec3(1, 2, 3), Vec3(kNan, 0, 0), Vec3(4, 5, 6), Vec3(0, kInf, 0), Vec3(0, 0, -kInf),
                       Vec3(7, 8, 9)};
  std::vector<Vec3> out{Vec3(9, 9, 9)};  // cleared first
  const CloudFilterStats s = filter_cloud(in, {}, out);
  EXPECT_EQ(s.points_in, 6u);
  EXPECT_EQ(s.non_finite, 3u);
  EXPECT_EQ(s.points_used, 3u);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0], Vec3(1, 2, 3));
  EXPECT_EQ(out[1], Vec3(4, 5, 6));
  EXPECT_EQ(out[2], Vec3(7, 8, 9));
}

TEST(CloudFilter, RegionBoxKeepsExactlyThePointsInside) {
  Rng rng(31);
  CloudFilter f;
  RegionBox box;
  box.X_cloud_box = Isometry::Identity();
  box.X_cloud_box.linear() = Eigen::AngleAxisd(0.7, unit(rng)).toRotationMatrix();
  box.X_cloud_box.translation() = Vec3(0.3, -0.2, 1.0);
  box.half_extents = Vec3(0.5, 0.2, 0.8);
  f.region = box;
  std::vector<Vec3> in;
  for (int i = 0; i < 20000; ++i) in.push_back(uni_vec(rng, -1.5, 2.5));
  std::vector<Vec3> out;
  const CloudFilterStats s = filter_cloud(in, f, out);
  std::size_t inside = 0;
  for (const Vec3& p : in) {
    const Vec3 b = box.X_cloud_box.inverse() * p;
    inside += (b.cwiseAbs().array() <= box.half_extents.array()).all();
  }
  EXPECT_EQ(s.points_used, inside);
  EXPECT_EQ(s.outside_region, in.size() - inside);
  EXPECT_GT(inside, 100u);
  for (const Vec3& p : out) EXPECT_TRUE(((box.X_cloud_box.inverse() * p).cwiseAbs().array() <= box.half_extents.array() + 1e-12).all());
}

TEST(CloudFilter, GroundDropsPointsAtOrBelowItsHeight) {
  CloudFilter f;
  GroundFilter g;
  g.normal = Vec3(0, 0, 1);
  g.offset = 0.5;
  g.height = 0.02;
  f.ground = g;
  std::vector<Vec3> in{Vec3(0, 0, 0.4), Vec3(0, 0, 0.51), Vec3(0, 0, 0.5201), Vec3(3, 1, 2)};
  std::vector<Vec3> out;
  const CloudFilterStats s = filter_cloud(in, f, out);
  EXPECT_EQ(s.ground, 2u);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], in[2]);
}

TEST(CloudFilter, RejectsInvalidFilters) {
  std::vector<Vec3> in{Vec3(0, 0, 0)}, out;
  CloudFilter f;
  f.self_padding = -0.01;
  EXPECT_THROW(filter_cloud(in, f, out), Error);
  f.self_padding = kNan;
  EXPECT_THROW(filter_cloud(in, f, out), Error);
  f = {};
  f.ground = GroundFilter{Vec3(0, 0, 2), 0.0, 0.0};
  EXPECT_THROW(filter_cloud(in, f, out), Error);
  f.ground = GroundFilter{Vec3(0, 0, 1), kNan, 0.0};
  EXPECT_THROW(filter_cloud(in, f, out), Error);
  f = {};
  f.region = RegionBox{Isometry::Identity(), Vec3(1, -1, 1)};
  EXPECT_THROW(filter_cloud(in, f, out), Error);
  f.region = RegionBox{Isometry::Identity(), Vec3(1, kInf, 1)};
  EXPECT_THROW(filter_cloud(in, f, out), Error);
  f = {};
  std::vector<Ssch> bodies{Ssch{{Vec3(0, 0, kNan)}, 0.1}};
  f.self_bodies = bodies;
  EXPECT_THROW(filter_cloud(in, f, out), Error);
  bodies[0] = Ssch{{}, 0.1};
  EXPECT_THROW(filter_cloud(in, f, out), Error);
}

// The self filter's contract, both ways: a point within the padding of some body is
// removed, a point farther than the padding from every body is kept. Points are drawn
// near the bodies' surfaces (offsets from -r to 3·padding) so many are close to the
// boundary; a band of 1e-9 relative around it is left to rounding.
TEST(CloudFilter, SelfFilterRemovesExactlyThePointsWithinThePadding) {
  Rng rng(32);
  const int kRuns = testing::scaled(40, 10);
  std::size_t removed = 0, kept = 0, near_in = 0, near_out = 0;
  for (int t = 0; t < kRuns; ++t) {
    std::vector<Ssch> bodies;
    const int n_bodies = 1 + static_cast<int>(rng() % 32);
    for (int b = 0; b < n_bodies; ++b) bodies.push_back(random_body(rng, 12, 1.0));
    CloudFilter f;
    f.self_bodies = bodies;
    f.self_padding = (t % 5 == 0) ? 0.0 : uni(rng, 0.0, 0.05);
    std::vector<Vec3> in;
    for (int i = 0; i < 3000; ++i) {
      if (i % 3 == 0) {
        in.push_back(uni_vec(rng, -1.5, 1.5));
        continue;
      }
      // Near a body's surface: a support point pushed out along the direction.
      const Ssch& b = bodies[rng() % bodies.size()];
      const Vec3 u = unit(rng);
      int arg = 0;
      for (int k = 1; k < static_cast<int>(b.points.size()); ++k)
        if (u.dot(b.points[k]) > u.dot(b.points[arg])) arg = k;
      in.push_back(b.points[arg] + u * (b.radius + uni(rng, -b.radius, 3.0 * f.self_padding + 1e-3)));
    }
    std::vector<Vec3> out;
    const CloudFilterStats s = filter_cloud(in, f, out);
    ASSERT_EQ(s.self_filtered + s.points_used, in.size());
    std::size_t j = 0;  // out keeps the order: walk both
    for (const Vec3& p : in) {
      double d = kInf;
      for (const Ssch& b : bodies)
        d = std::min(d, std::max(0.0, reference_point_hull_distance(b.points, p).distance - b.radius));
      const bool was_kept = j < out.size() && out[j] == p;
      if (was_kept) ++j;
      const double band = 1e-9 * (1.0 + d) + 1e-12;
      if (d <= f.self_padding - band) {
        ASSERT_FALSE(was_kept) << "a point " << d << " from a body was kept (padding " << f.self_padding << ")";
        ++removed;
        near_in += d >= f.self_padding - 1e-3;
      } else if (d > f.self_padding + band) {
        ASSERT_TRUE(was_kept) << "a point " << d << " from every body was removed (padding " << f.self_padding << ")";
        ++kept;
        near_out += d <= f.self_padding + 1e-3;
      }
    }
    ASSERT_EQ(j, out.size());
  }
  EXPECT_GT(removed, 1000u);
  EXPECT_GT(kept, 1000u);
  EXPECT_GT(near_in, 100u);  // not vacuous: many within 1 mm either side of the boundary
  EXPECT_GT(near_out, 100u);
}

// Points in scan lines, as a depth image gives them: consecutive points are close, so
// the filter's shortcuts (the last removing body first, the triangle inequality from the
// last point GJK removed) decide most of them. Checked both ways against the reference.
TEST(CloudFilter, SelfFilterOnScanLinesMatchesTheReference) {
  Rng rng(34);
  const int kRuns = testing::scaled(6, 3);
  std::size_t removed = 0, kept = 0;
  for (int t = 0; t < kRuns; ++t) {
    std::vector<Ssch> bodies;
    for (int b = 0; b < 8; ++b) bodies.push_back(random_body(rng, 12, 0.4));
    CloudFilter f;
    f.self_bodies = bodies;
    f.self_padding = uni(rng, 0.005, 0.05);
    std::vector<Vec3> in;
    const double z = uni(rng, -0.4, 0.4);
    for (double y = -0.5; y <= 0.5; y += 0.02)
      for (double x = -0.5; x <= 0.5; x += 0.003) in.push_back(Vec3(x, y, z + 0.01 * std::sin(20 * x)));
    std::vector<Vec3> out;
    filter_cloud(in, f, out);
    std::size_t j = 0;
    for (const Vec3& p : in) {
      double d = kInf;
      for (const Ssch& b : bodies)
        d = std::min(d, std::max(0.0, reference_point_hull_distance(b.points, p).distance - b.radius));
      const bool was_kept = j < out.size() && out[j] == p;
      if (was_kept) ++j;
      const double band = 1e-9 * (1.0 + d) + 1e-12;
      if (d <= f.self_padding - band) {
        ASSERT_FALSE(was_kept) << d;
        ++removed;
      } else if (d > f.self_padding + band) {
        ASSERT_TRUE(was_kept) << d;
        ++kept;
      }
    }
  }
  EXPECT_GT(removed, 1000u);
  EXPECT_GT(kept, 1000u);
}

TEST(CloudFilter, FiltersComposeAndEveryPointIsCountedOnce) {
  Rng rng(33);
  std::vector<Vec3> in;
  for (int i = 0; i < 5000; ++i) in.push_back(i % 50 == 0 ? Vec3(kNan, 0, 0) : uni_vec(rng, -1.0, 1.0));
  std::vector<Ssch> bodies{Ssch{{Vec3(0, 0, 0.3), Vec3(0.2, 0, 0.3)}, 0.1}};
  CloudFilter f;
  f.region = RegionBox{Isometry::Identity(), Vec3(0.8, 0.8, 0.8)};
  f.ground = GroundFilter{Vec3::UnitZ(), -0.5, 0.0};
  f.self_bodies = bodies;
  std::vector<Vec3> out;
  const CloudFilterStats s = filter_cloud(in, f, out);
  EXPECT_EQ(s.non_finite + s.outside_region + s.ground + s.self_filtered + s.points_used, s.points_in);
  EXPECT_GT(s.outside_region, 0u);
  EXPECT_GT(s.ground, 0u);
  EXPECT_GT(s.self_filtered, 0u);
  EXPECT_EQ(s.non_finite, 100u);
}

}  // namespace
}  // namespace kinsweep
