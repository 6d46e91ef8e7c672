// The sensed obstacle cloud and its distances: containment, conservative and tight
// distances against a brute force over the raw point balls, exactness of the
// hierarchy, limits, inflation, adversarial clouds, allocation and determinism.
// Contracts: docs/sensing.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "cloud_test_support.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/sensing/cloud_distance.hpp"
#include "kinsweep/sensing/cloud_filter.hpp"
#include "kinsweep/sensing/obstacle_cloud.hpp"
#include "support/allocation_counter.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using testing::sensing::brute_force;
using testing::sensing::random_body;
using testing::sensing::random_cloud;
using testing::sensing::Rng;
using testing::sensing::tol;
using testing::sensing::uni;
using testing::sensing::uni_vec;
using testing::sensing::unit;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Checks the structural invariants of the cloud and that every point ball lies in
/// some cell ball (exact point-to-ball test, long double).
void expect_containment(const ObstacleCloud& cloud, std::span<const Vec3> pts) {
  const auto cells = cloud.cells();
  const double r_p = cloud.point_radius();
  // Every cell ball is at most the voxel's half diagonal plus the point radius: the
  // bound the tightness proof uses.
  for (const CellBall& c : cells) {
    ASSERT_LE(c.radius, cloud.resolution() * std::sqrt(3.0) / 2.0 * (1 + 1e-12) + r_p * (1 + 1e-12) + 1e-15);
  }
  for (std::size_t i = 0; i < pts.size(); ++i) {
    bool inside = false;
    for (const CellBall& c : cells) {
      const long double dx = (long double)pts[i].x() - c.center.x(), dy = (long double)pts[i].y() - c.center.y(),
                        dz = (long double)pts[i].z() - c.center.z();
      if (std::sqrt(dx * dx + dy * dy + dz * dz) + (long double)r_p <= (long double)c.radius) {
        inside = true;
        break;
      }
    }
    ASSERT_TRUE(inside) << "point " << i << " is in no cell ball";
  }
  // Hierarchy: every cell in exactly one leaf, boxes hold their balls and children.
  const auto nodes = cloud.nodes();
  std::vector<int> owner(cells.size(), 0);
  for (const auto& n : nodes) {
    if (n.left < 0) {
      ASSERT_EQ(n.right, -1);
      for (int i = n.begin; i < n.begin + n.count; ++i) {
        ++owner[i];
        for (int k = 0; k < 3; ++k) {
          ASSERT_LE(n.lo[k], cells[i].center[k] - cells[i].radius);
          ASSERT_GE(n.hi[k], cells[i].center[k] + cells[i].radius);
        }
      }
    } else {
      const auto& l = nodes[n.left];
      const auto& r = nodes[n.right];
      ASSERT_EQ(l.begin, n.begin);
      ASSERT_EQ(l.count + r.count, n.count);
      ASSERT_EQ(r.begin, n.begin + l.count);
      ASSERT_TRUE((n.lo.array() <= l.lo.array()).all() && (n.lo.array() <= r.lo.array()).all());
      ASSERT_TRUE((n.hi.array() >= l.hi.array()).all() && (n.hi.array() >= r.hi.array()).all());
    }
  }
  for (int o : owner) ASSERT_EQ(o, 1);
  if (!cells.empty()) {
    ASSERT_EQ(nodes[0].begin, 0);
    ASSERT_EQ(nodes[0].count, static_cast<int>(cells.size()));
  }
}

TEST(ObstacleCloud, EveryPointBallLiesInACellBall) {
  Rng rng(11);
  const int kClouds = testing::scaled(60, 12);
  for (int t = 0; t < kClouds; ++t) {
    const auto pts = random_cloud(rng, 50 + static_cast<int>(rng() % 1500), uni(rng, 0.05, 1.0));
    CloudBuildOptions o;
    o.resolution = uni(rng, 0.005, 0.2);
    o.point_radius = (t % 5 == 0) ? 0.0 : uni(rng, 0.0, 0.03);
    const ObstacleCloud cloud = ObstacleCloud::build(pts, o);
    EXPECT_EQ(cloud.points_used(), pts.size());
    EXPECT_LE(cloud.cells().size(), pts.size());
    expect_containment(cloud, pts);
    if (HasFailure()) return;
  }
}

TEST(ObstacleCloud, HugeExtentForTheResolutionUsesTheExactFallback) {
  // 2 km at 0.1 mm: > 2^21 voxels per axis, beyond the Morton key.
  Rng rng(12);
  std::vector<Vec3> pts;
  for (int i = 0; i < 400; ++i) pts.push_back(uni_vec(rng, -1000.0, 1000.0));
  for (int i = 0; i < 200; ++i) pts.push_back(pts[i] + uni_vec(rng, -1e-4, 1e-4));  // shares cells
  const ObstacleCloud cloud = ObstacleCloud::build(pts, {1e-4, 1e-5});
  expect_containment(cloud, pts);
  EXPECT_LT(cloud.cells().size(), pts.size());
  CloudQueryScratch scratch;
  for (int i = 0; i < 50; ++i) {
    Ssch body = random_body(rng, 6, 1000.0);
    const CloudDistance d = cloud_distance(body.view(), cloud, {}, scratch);
    const double ref = brute_force(body, pts, cloud.point_radius());
    EXPECT_LE(d.distance, ref + 1e-9 * ref + 1e-9);
    EXPECT_GE(d.distance, ref - cloud.tightness() - 1e-9 * ref - 1e-9);
  }
}

TEST(ObstacleCloud, RejectsInvalidInputNamingIt) {
  std::vector<Vec3> pts(5, Vec3(0.1, 0.2, 0.3));
  pts[3].y() = std::numeric_limits<double>::quiet_NaN();
  try {
    ObstacleCloud::build(pts);
    FAIL() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("point 3"), std::string::npos) << e.what();
  }
  pts[3].y() = kInf;
  EXPECT_THROW(ObstacleCloud::build(pts), Error);
  pts[3].y() = 0.0;
  EXPECT_THROW(ObstacleCloud::build(pts, {0.0, 0.01}), Error);
  EXPECT_THROW(ObstacleCloud::build(pts, {-0.1, 0.01}), Error);
  EXPECT_THROW(ObstacleCloud::build(pts, {std::nan(""), 0.01}), Error);
  EXPECT_THROW(ObstacleCloud::build(pts, {0.02, -0.01}), Error);
  EXPECT_THROW(ObstacleCloud::build(pts, {0.02, kInf}), Error);
  // A failed rebuild leaves the cloud as it was.
  ObstacleCloud cloud = ObstacleCloud::build(pts);
  pts[0].x() = std::nan("");
  EXPECT_THROW(cloud.rebuild(pts), Error);
  EXPECT_EQ(cloud.points_used(), 5u);
  EXPECT_FALSE(cloud.empty());
}

/// The core Monte Carlo: conservative, tight, equal to the reference, with samples
/// provably near the boundary.
TEST(CloudDistance, ConservativeTightAndEqualToTheReference) {
  Rng rng(21);
  const int kClouds = testing::scaled(40, 10);
  const int kBodies = 25;
  CloudQueryScratch scratch;
  int samples = 0, near_boundary = 0, close = 0, contact = 0, tight_used = 0;
  double worst_loose = 0.0;
  for (int t = 0; t < kClouds; ++t) {
    const double size = uni(rng, 0.05, 0.6);
    const auto pts = random_cloud(rng, 20 + static_cast<int>(rng() % 600), size);
    CloudBuildOptions o;
    o.resolution = uni(rng, 0.01, 0.1);
    o.point_radius = (t % 4 == 0) ? 0.0 : uni(rng, 0.0, 0.02);
    const ObstacleCloud cloud = ObstacleCloud::build(pts, o);
    for (int b = 0; b < kBodies; ++b) {
      const Ssch body = random_body(rng, 12, 0.6 + size);
      const double inflation = (b % 3 == 0) ? uni(rng, 0.0, 0.05) : 0.0;
      CloudQueryOptions q;
      q.inflation = inflation;
      const CloudDistance d = cloud_distance(body.view(), cloud, q, scratch);
      const CloudDistance ref_cells = cloud_distance_reference(body.view(), cloud, inflation);
      const double ref = brute_force(body, pts, o.point_radius, inflation);
      ++samples;
      ASSERT_TRUE(d.exact);
      ASSERT_EQ(d.distance, ref_cells.distance) << "hierarchy != brute force over the cells";
      ASSERT_LE(d.distance, ref + tol(ref)) << "not conservative";
      ASSERT_GE(d.distance, ref - cloud.tightness() - tol(ref)) << "not tight";
      ASSERT_GE(d.cell, 0);
      worst_loose = std::max(worst_loose, (ref - d.distance) / cloud.tightness());
      if (ref - d.distance <= 0.05 * o.resolution) ++near_boundary;
      if (ref - d.distance >= 0.15 * cloud.tightness()) ++tight_used;
      if (ref < o.resolution) ++close;
      if (ref == 0.0) ++contact;
      // The witnesses realise the distance (up to rounding).
      if (d.distance > 0.0) {
        EXPECT_NEAR((d.witness_body - d.witness_cloud).norm(), d.distance, 1e-9 + 1e-9 * d.distance);
      }
    }
  }
  // Not vacuous: many samples at the conservative boundary, many close to the cloud,
  // some touching it, and some using a good part of the tightness allowance.
  EXPECT_GT(near_boundary, samples / 4);
  EXPECT_GT(close, samples / 50);
  EXPECT_GT(contact, 0);
  EXPECT_GT(tight_used, 0);
  std::printf("samples %d, near boundary %d, within h %d, contact %d, worst (ref-d)/tightness %.3f\n", samples,
              near_boundary, close, contact, worst_loose);
}

TEST(CloudDistance, PointsOnTheBodySurfaceGiveZero) {
  Rng rng(22);
  CloudQueryScratch scratch;
  const int kRuns = testing::scaled(200, 50);
  for (int t = 0; t < kRuns; ++t) {
    const Ssch body = random_body(rng, 12, 0.5);
    // Points on the surface: a hull point pushed out by the radius, and around it.
    std::vector<Vec3> pts;
    const Vec3 u = unit(rng);
    int arg = 0;
    for (int i = 1; i < static_cast<int>(body.points.size()); ++i)
      if (u.dot(body.points[i]) > u.dot(body.points[arg])) arg = i;
    const Vec3 surface = body.points[arg] + body.radius * u;
    pts.push_back(surface);
    for (int i = 0; i < 30; ++i) pts.push_back(surface + u * uni(rng, 0.0, 0.2) + uni_vec(rng, -0.05, 0.05));
    const ObstacleCloud cloud = ObstacleCloud::build(pts, {uni(rng, 0.005, 0.05), 0.0});
    const CloudDistance d = cloud_distance(body.view(), cloud, {}, scratch);
    EXPECT_EQ(d.distance, 0.0);
    EXPECT_TRUE(d.exact);
  }
}

TEST(CloudDistance, AdversarialClouds) {
  Rng rng(23);
  CloudQueryScratch scratch;
  Ssch body{{Vec3(0.0, 0.0, 0.0), Vec3(0.2, 0.0, 0.0), Vec3(0.0, 0.3, 0.1)}, 0.05};

  // Empty: infinity, exact.
  const ObstacleCloud empty;
  CloudDistance d = cloud_distance(body.view(), empty, {}, scratch);
  EXPECT_EQ(d.distance, kInf);
  EXPECT_TRUE(d.exact);
  EXPECT_EQ(d.cell, -1);
  EXPECT_EQ(cloud_distance(body.view(), ObstacleCloud::build({}), {}, scratch).distance, kInf);
  EXPECT_EQ(cloud_distance_reference(body.view(), empty).distance, kInf);

  // A single point: exact to it (its cell ball is the point ball).
  const std::vector<Vec3> one{Vec3(1.0, 0.5, -0.2)};
  const ObstacleCloud single = ObstacleCloud::build(one, {0.02, 0.01});
  d = cloud_distance(body.view(), single, {}, scratch);
  const double ref = brute_force(body, one, 0.01);
  EXPECT_NEAR(d.distance, ref, tol(ref));
  EXPECT_LE(d.distance, ref + tol(ref));

  // Duplicates: one cell, radius the point radius.
  const std::vector<Vec3> dup(1000, Vec3(0.5, 0.5, 0.5));
  const ObstacleCloud dups = ObstacleCloud::build(dup, {0.02, 0.01});
  ASSERT_EQ(dups.cells().size(), 1u);
  EXPECT_EQ(dups.cells()[0].center, Vec3(0.5, 0.5, 0.5));
  EXPECT_LE(dups.cells()[0].radius, 0.01 * (1 + 1e-14));
  EXPECT_NEAR(cloud_distance(body.view(), dups, {}, scratch).distance, brute_force(body, {dup.data(), 1}, 0.01),
              1e-12);

  // 10^6 points in one voxel: one cell holding every point ball.
  std::vector<Vec3> dense;
  const int kDense = testing::scaled(1000000, 100000);
  dense.reserve(kDense);
  const Vec3 base(0.40, -0.60, 0.80);  // multiples of h: the voxel is [base, base + h)
  for (int i = 0; i < kDense; ++i) dense.push_back(base + Vec3(0.0012, 0.0012, 0.0012) + uni_vec(rng, 0.0, 0.0176));
  const ObstacleCloud dense_cloud = ObstacleCloud::build(dense, {0.02, 0.005});
  EXPECT_EQ(dense_cloud.cells().size(), 1u);  // the grid is the multiples of h
  for (int i = 0; i < kDense; i += 997) {
    bool in = false;
    for (const CellBall& c : dense_cloud.cells()) in |= (dense[i] - c.center).norm() + 0.005 <= c.radius;
    ASSERT_TRUE(in);
  }
  for (int t = 0; t < 20; ++t) {
    const Ssch b = random_body(rng, 8, 1.0);
    const double r2 = brute_force(b, {dense.data(), 5000}, 0.005);  // a subset: an upper bound of the truth
    const CloudDistance dd = cloud_distance(b.view(), dense_cloud, {}, scratch);
    EXPECT_LE(dd.distance, r2 + tol(r2));
    EXPECT_GE(dd.distance, r2 - dense_cloud.tightness() - tol(r2));
  }

  // Every entry NaN, through the filter: nothing left, infinity.
  std::vector<Vec3> nans(1000, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
  std::vector<Vec3> kept;
  const CloudFilterStats st = filter_cloud(nans, {}, kept);
  EXPECT_EQ(st.non_finite, 1000u);
  EXPECT_EQ(st.points_used, 0u);
  const ObstacleCloud none = ObstacleCloud::build(kept);
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(cloud_distance(body.view(), none, {}, scratch).distance, kInf);
}

TEST(CloudDistance, NanOrInvalidInputGivesZeroNeverLarge) {
  Rng rng(24);
  const auto pts = random_cloud(rng, 300, 0.3);
  const ObstacleCloud cloud = ObstacleCloud::build(pts);
  const ObstacleCloud empty;
  CloudQueryScratch scratch;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Ssch body{{Vec3(2.0, 2.0, 2.0), Vec3(2.1, 2.0, 2.0)}, 0.05};
  auto expect_stop = [&](const Ssch& b, const CloudQueryOptions& o) {
    for (const ObstacleCloud* c : {&cloud, &empty}) {
      const CloudDistance d = cloud_distance(b.view(), *c, o, scratch);
      EXPECT_EQ(d.distance, 0.0);
      EXPECT_FALSE(d.exact);
      EXPECT_EQ(cloud_distance_reference(b.view(), *c, o.inflation).distance, 0.0);
    }
  };
  Ssch bad = body;
  bad.points[1].y() = nan;
  expect_stop(bad, {});
  bad = body;
  bad.points[0].x() = kInf;
  expect_stop(bad, {});
  bad = body;
  bad.radius = nan;
  expect_stop(bad, {});
  bad.radius = -0.1;
  expect_stop(bad, {});
  bad.points.clear();
  bad.radius = 0.0;
  expect_stop(bad, {});
  CloudQueryOptions o;
  o.inflation = nan;
  expect_stop(body, o);
  o.inflation = -1e-3;
  expect_stop(body, o);
  // NaN stop_above: no early stop, the exact distance.
  o = {};
  o.stop_above = nan;
  const CloudDistance d = cloud_distance(body.view(), cloud, o, scratch);
  EXPECT_TRUE(d.exact);
  EXPECT_EQ(d.distance, cloud_distance_reference(body.view(), cloud).distance);
  // Infinite inflation: everything touches.
  o = {};
  o.inflation = kInf;
  EXPECT_EQ(cloud_distance(body.view(), cloud, o, scratch).distance, 0.0);
  // A cloud deeper than the scratch: 0, not a wrong answer.
  CloudQueryScratch shallow(1);
  ASSERT_GT(cloud.depth(), 1);
  const CloudDistance s = cloud_distance(body.view(), cloud, {}, shallow);
  EXPECT_EQ(s.distance, 0.0);
  EXPECT_FALSE(s.exact);
}

// One random case of the query limits: a cloud, a body, an inflation (every other case),
// and the exact distance without limits.
struct LimitCase {
  ObstacleCloud cloud;
  Ssch body;
  CloudQueryOptions options;
  CloudDistance exact;
};

LimitCase limit_case(Rng& rng, int t, CloudQueryScratch& scratch) {
  LimitCase c;
  const auto pts = random_cloud(rng, 50 + static_cast<int>(rng() % 800), uni(rng, 0.1, 0.6));
  c.cloud = ObstacleCloud::build(pts, {uni(rng, 0.01, 0.05), uni(rng, 0.0, 0.01)});
  c.body = random_body(rng, 10, 1.2);
  c.options.inflation = (t % 2) ? uni(rng, 0.0, 0.03) : 0.0;
  c.exact = cloud_distance(c.body.view(), c.cloud, c.options, scratch);
  return c;
}

TEST(CloudDistance, StopAboveAndMaxExactGiveFlaggedLowerBounds) {
  Rng rng(25);
  CloudQueryScratch scratch;
  const int kRuns = testing::scaled(1500, 300);
  int stopped = 0, limited = 0, exact_anyway = 0;
  for (int t = 0; t < kRuns; ++t) {
    const LimitCase c = limit_case(rng, t, scratch);
    const ObstacleCloud& cloud = c.cloud;
    const Ssch& body = c.body;
    const CloudQueryOptions& o = c.options;
    const CloudDistance& exact = c.exact;
    ASSERT_TRUE(exact.exact);
    CloudQueryOptions s = o;
    s.stop_above = uni(rng, 0.0, 1.5) * exact.distance;
    const CloudDistance a = cloud_distance(body.view(), cloud, s, scratch);
    ASSERT_LE(a.distance, exact.distance);
    if (a.exact) {
      ASSERT_EQ(a.distance, exact.distance);
      ++exact_anyway;
    } else {
      ASSERT_GT(a.distance, s.stop_above) << "stopped below stop_above";
      ++stopped;
    }
    CloudQueryOptions m = o;
    m.max_exact = static_cast<int>(rng() % 6);
    const CloudDistance b = cloud_distance(body.view(), cloud, m, scratch);
    ASSERT_LE(b.cells_checked, m.max_exact);
    ASSERT_LE(b.distance, exact.distance);
    if (b.exact) {
      ASSERT_EQ(b.distance, exact.distance);
    } else {
      ++limited;
    }
  }
  EXPECT_GT(stopped, kRuns / 10);
  EXPECT_GT(limited, kRuns / 10);
  EXPECT_GT(exact_anyway, kRuns / 10);
}

/// stop_at_or_below: once a cell that near is found the query stops, with a certified
/// lower bound at most that distance; a body farther than it gets its exact distance.
TEST(CloudDistance, StopAtOrBelowGivesALowerBoundAtMostItsThreshold) {
  Rng rng(26);
  CloudQueryScratch scratch;
  const int kRuns = testing::scaled(1500, 300);
  int early = 0, beyond = 0, fewer = 0;
  for (int t = 0; t < kRuns; ++t) {
    const LimitCase c = limit_case(rng, t, scratch);
    const ObstacleCloud& cloud = c.cloud;
    const Ssch& body = c.body;
    const CloudDistance& exact = c.exact;
    CloudQueryOptions s = c.options;
    // Thresholds on both sides of the exact distance, and above every cell of the cloud.
    s.stop_at_or_below = t % 5 == 0 ? 10.0 : uni(rng, 0.0, 2.0) * exact.distance;
    const CloudDistance a = cloud_distance(body.view(), cloud, s, scratch);
    ASSERT_LE(a.distance, exact.distance);
    if (exact.distance > s.stop_at_or_below) {
      ASSERT_EQ(a.distance, exact.distance);
      ASSERT_TRUE(a.exact);
      ++beyond;
    } else {
      ASSERT_LE(a.distance, s.stop_at_or_below);
      ASSERT_GE(a.distance, 0.0);
      ++early;
      fewer += a.cells_checked < exact.cells_checked;
    }
  }
  EXPECT_GT(early, kRuns / 10);
  EXPECT_GT(beyond, kRuns / 10);
  EXPECT_GT(fewer, early / 10);  // it does save work
}

/// exact_within: a certified lower bound at most the tolerance below the exact value,
/// flagged unless it is the exact value; 0, NaN and negative tolerances are exact.
TEST(CloudDistance, ExactWithinGivesALowerBoundWithinTheTolerance) {
  Rng rng(30);
  CloudQueryScratch scratch;
  const int kRuns = testing::scaled(800, 160);
  int inexact = 0;
  long cells_within = 0, cells_exact = 0;
  for (int t = 0; t < kRuns; ++t) {
    const auto pts = random_cloud(rng, 50 + static_cast<int>(rng() % 800), uni(rng, 0.1, 0.6));
    const ObstacleCloud cloud = ObstacleCloud::build(pts, {uni(rng, 0.01, 0.05), uni(rng, 0.0, 0.01)});
    const Ssch body = random_body(rng, 10, 1.2);
    CloudQueryOptions o;
    o.inflation = (t % 2) ? uni(rng, 0.0, 0.03) : 0.0;
    const CloudDistance exact = cloud_distance(body.view(), cloud, o, scratch);
    ASSERT_TRUE(exact.exact);
    CloudQueryOptions w = o;
    w.exact_within = (t % 3 == 0) ? uni(rng, 0.0, 0.002) : uni(rng, 0.0, 0.05);
    const CloudDistance d = cloud_distance(body.view(), cloud, w, scratch);
    ASSERT_LE(d.distance, exact.distance);
    ASSERT_GE(d.distance, exact.distance - w.exact_within);
    // Fewer cells on the whole; not in every run: a cell the tolerance skips may be the
    // one whose slab would have pruned others later.
    cells_within += d.cells_checked;
    cells_exact += exact.cells_checked;
    if (d.exact) {
      ASSERT_EQ(d.distance, exact.distance);
    } else {
      ++inexact;
    }
    for (const double off : {0.0, -1.0, std::nan("")}) {
      CloudQueryOptions z = o;
      z.exact_within = off;
      const CloudDistance e = cloud_distance(body.view(), cloud, z, scratch);
      ASSERT_TRUE(e.exact);
      ASSERT_EQ(e.distance, exact.distance);
      ASSERT_EQ(e.nodes_visited, exact.nodes_visited);
    }
  }
  EXPECT_GT(inexact, kRuns / 10);
  EXPECT_LT(cells_within, cells_exact);
}

TEST(CloudDistance, StopAboveClearsFarBodiesCheaply) {
  Rng rng(26);
  const auto pts = random_cloud(rng, 20000, 0.5);
  const ObstacleCloud cloud = ObstacleCloud::build(pts);
  CloudQueryScratch scratch;
  Ssch far{{Vec3(5.0, 5.0, 5.0)}, 0.1};
  CloudQueryOptions o;
  o.stop_above = 0.1;
  const CloudDistance d = cloud_distance(far.view(), cloud, o, scratch);
  EXPECT_FALSE(d.exact);
  EXPECT_GT(d.distance, 0.1);
  EXPECT_LE(d.nodes_visited, 1);
  EXPECT_EQ(d.cells_checked, 0);
}

TEST(CloudDistance, InflationShiftsTheDistanceDownByItsAmount) {
  Rng rng(27);
  CloudQueryScratch scratch;
  const int kRuns = testing::scaled(300, 60);
  for (int t = 0; t < kRuns; ++t) {
    const auto pts = random_cloud(rng, 200, 0.3);
    const ObstacleCloud cloud = ObstacleCloud::build(pts, {0.03, 0.005});
    const Ssch body = random_body(rng, 8, 1.0);
    const double base = cloud_distance(body.view(), cloud, {}, scratch).distance;
    CloudQueryOptions o;
    o.inflation = uni(rng, 0.0, 0.3);
    const CloudDistance d = cloud_distance(body.view(), cloud, o, scratch);
    EXPECT_NEAR(d.distance, std::max(0.0, base - o.inflation), 1e-12 + 1e-12 * base);
    EXPECT_LE(d.distance, std::max(0.0, base - o.inflation) + 1e-15);
    if (d.distance > 0.0) {  // the cloud witness lies on the grown ball
      const CellBall& c = cloud.cells()[d.cell];
      EXPECT_NEAR((d.witness_cloud - c.center).norm(), c.radius + o.inflation, 1e-9);
    }
  }
}

TEST(CloudDistance, DoesNotAllocateAndIsDeterministic) {
  Rng rng(28);
  const auto pts = random_cloud(rng, 30000, 0.8);
  const ObstacleCloud cloud = ObstacleCloud::build(pts);
  std::vector<Ssch> bodies;
  for (int i = 0; i < 64; ++i) bodies.push_back(random_body(rng, 12, 1.5));
  CloudQueryScratch scratch(cloud.depth());
  std::vector<CloudDistance> first(bodies.size()), second(bodies.size());
  CloudQueryOptions o;
  o.inflation = 0.01;
  const long before = testing::allocations.load();
  for (std::size_t i = 0; i < bodies.size(); ++i) first[i] = cloud_distance(bodies[i].view(), cloud, o, scratch);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    CloudQueryOptions s = o;
    s.stop_above = 0.05;
    s.max_exact = 3;
    (void)cloud_distance(bodies[i].view(), cloud, s, scratch);
  }
  EXPECT_EQ(testing::allocations.load() - before, 0);
  // Twice, from a rebuilt cloud: bit-identical.
  const ObstacleCloud again = ObstacleCloud::build(pts);
  for (std::size_t i = 0; i < bodies.size(); ++i) second[i] = cloud_distance(bodies[i].view(), again, o, scratch);
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    EXPECT_EQ(std::memcmp(&first[i].distance, &second[i].distance, sizeof(double)), 0);
    EXPECT_EQ(first[i].cell, second[i].cell);
    EXPECT_EQ(first[i].witness_body, second[i].witness_body);
    EXPECT_EQ(first[i].cells_checked, second[i].cells_checked);
  }
  ASSERT_EQ(cloud.cells().size(), again.cells().size());
  EXPECT_EQ(std::memcmp(cloud.cells().data(), again.cells().data(), cloud.cells().size_bytes()), 0);
}

TEST(ObstacleCloud, RebuildReusesItsBuffers) {
  Rng rng(29);
  const auto big = random_cloud(rng, 50000, 1.0);
  const auto small = random_cloud(rng, 20000, 1.0);
  ObstacleCloud cloud;
  cloud.rebuild(big);
  const long before = testing::allocations.load();
  cloud.rebuild(small);
  cloud.rebuild(big);
  EXPECT_EQ(testing::allocations.load() - before, 0);
  const ObstacleCloud fresh = ObstacleCloud::build(big);
  ASSERT_EQ(fresh.cells().size(), cloud.cells().size());
  EXPECT_EQ(std::memcmp(fresh.cells().data(), cloud.cells().data(), cloud.cells().size_bytes()), 0);
  EXPECT_EQ(fresh.depth(), cloud.depth());
}

}  // namespace
}  // namespace kinsweep
