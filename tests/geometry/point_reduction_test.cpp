// reduce_points: every dropped point lies within the radius growth of the kept hull, with
// the triangle bound alone and with exact hull queries (PointReducer's tightener), and
// the growth is no more than the farthest point's distance to its nearest kept point.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/geometry/point_reduction.hpp"
#include "kinsweep/tree/chain_sweep.hpp"

namespace kinsweep {
namespace {

TEST(PointReduction, ConservativeOnRandomClouds) {
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n;
  std::uniform_real_distribution<double> u(0, 1);
  long checks = 0, filled = 0;
  double worst = -1.0, sum_e = 0.0, sum_exact = 0.0, sum_nearest = 0.0;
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
    // Odd trials fill the cap's free slots (reduce(..., fill = true), as lifted volumes do).
    const bool fill = trial % 2 == 1;
    PointReducer reducer(cap, count);
    double e = -1;
    const std::size_t kept = reducer.reduce(pts.data(), count, &e, fill);
    filled += fill && kept > std::min<std::size_t>(cap, count) / 2;
    ASSERT_LE(kept, std::max(cap, std::size_t(0)) < count ? cap : count);

    ASSERT_GE(e, 0.0);
    const std::span<const Vec3> hull(pts.data(), kept);
    double exact = 0.0, nearest = 0.0;
    for (const Vec3& p : original) {
      const double d = reference_point_hull_distance(hull, p).distance;
      ASSERT_LE(d, e + 1e-12 * (1 + offset.norm())) << "trial " << trial;
      worst = std::max(worst, d - e);
      exact = std::max(exact, d);
      double to_kept = std::numeric_limits<double>::infinity();
      for (const Vec3& k : hull) to_kept = std::min(to_kept, (p - k).norm());
      nearest = std::max(nearest, to_kept);
      ++checks;
    }
    // From above: each dropped point's bound is at most its distance to its nearest kept
    // point (the triangle's vertex), so e cannot exceed the largest such distance.
    ASSERT_LE(e, nearest * (1 + 1e-12) + 1e-12 * (1 + offset.norm())) << "trial " << trial;
    sum_e += e, sum_exact += exact, sum_nearest += nearest;
  }
  std::printf("point reduction: %ld points checked, worst d - e = %.3e, %ld filled sets; sums of e %.3f, "
              "of the exact growth %.3f, of the nearest-kept bound %.3f\n",
              checks, worst, filled, sum_e, sum_exact, sum_nearest);
  EXPECT_GT(filled, 20);  // the fill ran
  EXPECT_LT(sum_e, sum_nearest);  // the triangles tighten the nearest-point bound
}

// Hull queries (WorkspaceOptions::reduction_hull_queries) on the points the triangle
// bound covers worst: still conservative for every point, never looser than the worst
// triangle bound, exact once every dropped point is queried, and tighter on clusters
// (the sets Circ2 and the vehicle operations write).
TEST(PointReduction, HullQueriesStayConservativeAndTighten) {
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> n;
  long checks = 0, tightened = 0, clustered = 0;
  double worst = -1.0, sum_plain = 0.0, sum_queried = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t cap = 8 + rng() % 40;
    const std::size_t count = cap + 1 + rng() % 200;
    const bool clusters = trial % 2 == 0;
    std::vector<Vec3> pts;
    for (std::size_t i = 0; i < count; ++i) {
      Vec3 p(n(rng), n(rng), n(rng));
      if (clusters) p = Vec3(double(i % 2), double(i % 3), double(i % 5 == 0)) + 0.05 * p;
      pts.push_back(Vec3(1, 2, 3) + p);
    }
    const std::vector<Vec3> original = pts;
    double plain = 0.0;
    for (const int queries : {0, 1, 4, 1000}) {
      std::vector<Vec3> work = original;
      PointReducer reducer(cap, count, reduction_hull_bound, queries);
      double e = -1;
      const std::size_t kept = reducer.reduce(work.data(), count, &e, trial % 4 < 2);
      const std::span<const Vec3> hull(work.data(), kept);
      double exact = 0.0;
      for (const Vec3& p : original) {
        const double d = reference_point_hull_distance(hull, p).distance;
        ASSERT_LE(d, e + 1e-12 * 10) << "trial " << trial << " queries " << queries;
        worst = std::max(worst, d - e);
        exact = std::max(exact, d);
        ++checks;
      }
      if (queries == 1000) EXPECT_NEAR(e, exact, 1e-9) << "trial " << trial;  // every point queried
      if (queries == 0) plain = e;
      if (clusters && queries == 4) sum_plain += plain, sum_queried += e, tightened += e < plain, ++clustered;
    }
  }
  std::printf("hull queries: %ld points checked, worst d - e = %.3e; clustered sets: mean growth %.4f plain, "
              "%.4f with 4 queries, tighter in %ld of %ld\n",
              checks, worst, sum_plain / clustered, sum_queried / clustered, tightened, clustered);
  EXPECT_LT(sum_queried, 0.8 * sum_plain);  // not vacuous: the queries tighten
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
