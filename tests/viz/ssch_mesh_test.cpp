// SSCH tessellation against the exact point-to-SSCH distance (GJK with a one-point SSCH):
// watertight and outward on every shape, vertices and triangle samples within the tolerance
// band of the surface and inside the SSCH, the surface covered to the tolerance, and the
// error shrinking with the resolution.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/viz/ssch_mesh.hpp"
#include "support/sampling.hpp"

namespace kinsweep::viz {
namespace {

using testing::Rng;

constexpr double kEps = 1e-9;

/// Exact distance from x to conv(points).
double core_distance(std::span<const Vec3> points, const Vec3& x) {
  const DistanceResult d = ssch_distance(SschView{std::span<const Vec3>(&x, 1), 0.0}, SschView{points, 0.0});
  EXPECT_TRUE(is_exact(d.status));
  return d.status == DistanceStatus::Overlap ? 0.0 : d.core_distance;
}

double support(std::span<const Vec3> points, const Vec3& u) {
  double h = -std::numeric_limits<double>::infinity();
  for (const Vec3& p : points) h = std::max(h, p.dot(u));
  return h;
}

/// Every directed edge once and its reverse once: each edge in exactly two triangles, with
/// opposite (consistent) orientations. Returns the number of undirected edges.
std::size_t check_closed(const TriangleMesh& mesh) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : mesh.triangles) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second << " repeated";
    const auto reverse = directed.find({edge.second, edge.first});
    EXPECT_TRUE(reverse != directed.end() && reverse->second == 1) << "edge " << edge.first << "-" << edge.second;
  }
  return directed.size() / 2;
}

struct Errors {
  double vertex_gap = 0.0;   ///< largest r - d(v, core) over vertices
  double sample_gap = 0.0;   ///< largest r - d(x, core) over triangle samples
  double support_gap = 0.0;  ///< largest h_S(u) - h_mesh(u) over directions
};

/// All checks of a mesh of a full-dimensional SSCH (r > 0, or r = 0 with a solid core).
Errors check_mesh(const TriangleMesh& mesh, std::span<const Vec3> points, double r, const TessellationOptions& options,
                  Rng& rng) {
  const double tol = tessellation_tolerance(r, options);
  Errors e;
  EXPECT_EQ(mesh.normals.size(), mesh.vertices.size());
  EXPECT_GE(mesh.triangles.size(), 4u);

  // Topology: closed, consistently oriented, a sphere, no unused vertex.
  const std::size_t edges = check_closed(mesh);
  std::set<std::uint32_t> used;
  for (const auto& t : mesh.triangles) used.insert(t.begin(), t.end());
  EXPECT_EQ(used.size(), mesh.vertices.size());
  EXPECT_EQ(static_cast<long>(mesh.vertices.size()) - static_cast<long>(edges) + static_cast<long>(mesh.triangles.size()),
            2);

  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : points) centre += p;
  centre /= static_cast<double>(points.size());

  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& v = mesh.vertices[i];
    const double d = core_distance(points, v);
    EXPECT_LE(d, r + kEps);
    e.vertex_gap = std::max(e.vertex_gap, r - d);
    EXPECT_NEAR(mesh.normals[i].norm(), 1.0, 1e-9);
    if (r > 0) EXPECT_GT(mesh.normals[i].dot(v - centre), 0.0);  // S convex, centre inside
  }
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    // Outward: the core's centre lies behind every face (slivers have no reliable normal).
    if (n.norm() > 1e-12) EXPECT_GT(n.normalized().dot(a - centre), 0.0);
    for (int s = 0; s < 2; ++s) {
      double u = testing::uniform(rng, 0, 1), w = testing::uniform(rng, 0, 1);
      if (u + w > 1) u = 1 - u, w = 1 - w;
      const Vec3 x = a + u * (b - a) + w * (c - a);
      const double d = core_distance(points, x);
      EXPECT_LE(d, r + kEps);  // inside the SSCH
      e.sample_gap = std::max(e.sample_gap, r - d);
    }
  }
  for (int k = 0; k < 200; ++k) {
    const Vec3 u = testing::random_unit(rng);
    e.support_gap = std::max(e.support_gap, support(points, u) + r - support(mesh.vertices, u));
  }
  EXPECT_LE(e.vertex_gap, tol + kEps);
  EXPECT_LE(e.sample_gap, tol + kEps);
  EXPECT_LE(e.support_gap, tol + kEps);
  return e;
}

/// A seeded shape of one of the kinds the tessellation must handle.
std::vector<Vec3> random_shape(Rng& rng, int kind) {
  const Vec3 origin(testing::uniform(rng, -1, 1), testing::uniform(rng, -1, 1), testing::uniform(rng, -1, 1));
  const double size = testing::uniform(rng, 0.05, 1.0);
  const int n = 2 + static_cast<int>(rng() % 30);
  std::vector<Vec3> p;
  switch (kind) {
    case 0:  // one point
      p.push_back(origin);
      break;
    case 1:  // two points
      p = {origin, origin + size * testing::random_unit(rng)};
      break;
    case 2: {  // collinear
      const Vec3 axis = testing::random_unit(rng);
      for (int i = 0; i < n; ++i) p.push_back(origin + testing::uniform(rng, -size, size) * axis);
      break;
    }
    case 3: {  // coplanar
      const Vec3 e1 = testing::random_unit(rng);
      const Vec3 e2 = e1.cross(testing::random_unit(rng)).normalized();
      for (int i = 0; i < n + 1; ++i)
        p.push_back(origin + testing::uniform(rng, -size, size) * e1 + testing::uniform(rng, -size, size) * e2);
      break;
    }
    case 4:  // solid cloud
      for (int i = 0; i < n + 3; ++i) p.push_back(origin + size * testing::in_ball(rng, 1.0));
      break;
    case 5: {  // nearly flat and nearly collinear: thickness far below the tolerance
      const Vec3 e1 = testing::random_unit(rng);
      const Vec3 e2 = e1.cross(testing::random_unit(rng)).normalized();
      const Vec3 e3 = e1.cross(e2);
      const double thin = std::pow(10.0, -testing::uniform(rng, 5, 12)) * size;
      const double second = rng() % 2 ? size : thin;
      for (int i = 0; i < n + 2; ++i)
        p.push_back(origin + testing::uniform(rng, -size, size) * e1 + testing::uniform(rng, -second, second) * e2 +
                    testing::uniform(rng, -thin, thin) * e3);
      break;
    }
    case 6: {  // two tight clusters
      const Vec3 other = origin + size * testing::random_unit(rng);
      for (int i = 0; i < n; ++i)
        p.push_back((i % 2 ? origin : other) + 1e-11 * testing::in_ball(rng, 1.0));
      break;
    }
    default: {  // a rotated box with duplicated and near-duplicated corners
      const Mat3 R = testing::random_rotation(rng, std::numbers::pi);
      for (int i = 0; i < 8; ++i) {
        const Vec3 c = origin + R * Vec3(i & 1 ? size : -size, i & 2 ? 0.5 * size : -0.5 * size, i & 4 ? 0.2 * size : -0.2 * size);
        p.push_back(c);
        p.push_back(c);
        p.push_back(c + Vec3::Constant(1e-14));
      }
      break;
    }
  }
  return p;
}

TEST(Tessellate, RandomShapesAreWatertightAndWithinTolerance) {
  const int kTrials = 320;
  Rng rng(20240605);
  int shapes = 0;
  double worst_ratio = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const int kind = trial % 8;
    const std::vector<Vec3> points = random_shape(rng, kind);
    const double r = testing::uniform(rng, 0.005, 0.3);
    const TessellationOptions options{4 + static_cast<int>(rng() % 21)};
    SCOPED_TRACE("trial " + std::to_string(trial) + " kind " + std::to_string(kind) + " segments " +
                 std::to_string(options.segments));
    const TriangleMesh mesh = tessellate(SschView{points, r}, options);
    const Errors e = check_mesh(mesh, points, r, options, rng);
    worst_ratio = std::max(worst_ratio, e.support_gap / tessellation_tolerance(r, options));
    ++shapes;
  }
  EXPECT_EQ(shapes, kTrials);
  // The bound is tight: some direction comes close to it (the check is not vacuous).
  EXPECT_GT(worst_ratio, 0.5);
}

TEST(Tessellate, PlainHullOfSolidCoreIsItsConvexHull) {
  Rng rng(7);
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Vec3> points = random_shape(rng, trial % 2 ? 4 : 7);
    const TriangleMesh mesh = tessellate(SschView{points, 0.0});
    check_mesh(mesh, points, 0.0, {}, rng);
    for (const Vec3& v : mesh.vertices)  // vertices are input points
      EXPECT_TRUE(std::any_of(points.begin(), points.end(), [&](const Vec3& p) { return p == v; }));
  }
}

TEST(Tessellate, SphereIsTheDirectionPolytopeWithTheDerivedInradius) {
  const Vec3 centre(0.3, -0.2, 1.0);
  for (int segments : {4, 5, 6, 8, 10, 16, 31, 64}) {
    const TessellationOptions options{segments};
    const TriangleMesh mesh = tessellate(SschView{std::span<const Vec3>(&centre, 1), 1.0}, options);
    const int bands = (segments + 1) / 2;
    EXPECT_EQ(mesh.vertices.size(), static_cast<std::size_t>(segments * (bands - 1) + 2));
    for (const Vec3& v : mesh.vertices) EXPECT_NEAR((v - centre).norm(), 1.0, 1e-12);
    double inradius = 1.0;
    for (const auto& t : mesh.triangles) {
      const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
      if (n.norm() < 1e-12) continue;
      inradius = std::min(inradius, n.normalized().dot(mesh.vertices[t[0]] - centre));
    }
    const double tol = tessellation_tolerance(1.0, options);
    EXPECT_GE(inradius, 1.0 - tol - 1e-12) << segments;
    if (bands % 2 == 1) EXPECT_NEAR(inradius, 1.0 - tol, 1e-9) << segments;  // a band on the equator: exact
  }
}

TEST(Tessellate, ErrorShrinksWithResolution) {
  Rng rng(99);
  const std::vector<Vec3> capsule{{0, 0, 0}, {0.4, 0.1, -0.2}};
  const std::vector<Vec3> slab{{0, 0, 0}, {0.5, 0, 0}, {0.5, 0.3, 0}, {0, 0.3, 0.0}};
  const std::vector<Vec3> cloud = random_shape(rng, 4);
  for (const auto* points : {&capsule, &slab, &cloud}) {
    double previous_gap = std::numeric_limits<double>::infinity(), previous_tol = previous_gap;
    for (int segments : {6, 12, 24, 48}) {
      const TessellationOptions options{segments};
      const double r = 0.1;
      const TriangleMesh mesh = tessellate(SschView{*points, r}, options);
      Rng directions(5);
      double gap = 0.0;
      for (int k = 0; k < 4000; ++k) {
        const Vec3 u = testing::random_unit(directions);
        gap = std::max(gap, support(*points, u) + r - support(mesh.vertices, u));
      }
      const double tol = tessellation_tolerance(r, options);
      EXPECT_LE(gap, tol + kEps);
      EXPECT_LT(gap, previous_gap) << segments;
      EXPECT_LT(tol, previous_tol);
      EXPECT_GT(gap, 0.1 * tol);  // the error tracks the bound, it does not just stay below it
      previous_gap = gap;
      previous_tol = tol;
    }
  }
  // Quadratic convergence: doubling the segments quarters the bound.
  EXPECT_NEAR(tessellation_tolerance(1.0, {64}) / tessellation_tolerance(1.0, {128}), 4.0, 0.05);
}

TEST(Tessellate, DegenerateInputs) {
  Rng rng(3);
  const Vec3 p(1, 2, 3);
  // Two equal points: the sphere.
  const std::vector<Vec3> twice{p, p};
  const TriangleMesh sphere = tessellate(SschView{twice, 0.2});
  check_mesh(sphere, twice, 0.2, {}, rng);
  EXPECT_EQ(sphere.vertices.size(), tessellate(SschView{std::span<const Vec3>(&p, 1), 0.2}).vertices.size());

  // Radius 0, flat: a double-sided polygon with opposite normals.
  const std::vector<Vec3> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}, {1, 1, 0}};
  const TriangleMesh flat = tessellate(SschView{square, 0.0});
  ASSERT_EQ(flat.vertices.size(), 8u);
  ASSERT_EQ(flat.triangles.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR(std::abs(flat.normals[i].z()), 1.0, 1e-12);
    EXPECT_NEAR(flat.normals[i].z(), -flat.normals[i + 4].z(), 1e-12);
  }
  for (const auto& t : flat.triangles) {
    const Vec3 n = (flat.vertices[t[1]] - flat.vertices[t[0]]).cross(flat.vertices[t[2]] - flat.vertices[t[0]]);
    EXPECT_GT(n.dot(flat.normals[t[0]]), 0.0);  // each side faces its normal
  }
  // The same square with a radius: a closed slab.
  check_mesh(tessellate(SschView{square, 0.05}), square, 0.05, {}, rng);

  // Radius 0, a segment or a point: no surface.
  const std::vector<Vec3> segment{{0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}};
  EXPECT_TRUE(tessellate(SschView{segment, 0.0}).triangles.empty());
  EXPECT_TRUE(tessellate(SschView{std::span<const Vec3>(&p, 1), 0.0}).triangles.empty());

  // A radius negligible against a flat core is drawn as the flat polygon.
  const TriangleMesh thin = tessellate(SschView{square, 1e-13});
  EXPECT_FALSE(thin.triangles.empty());

  // Many points: the core's extreme points are found first.
  std::vector<Vec3> many;
  for (int i = 0; i < 1500; ++i) many.push_back(testing::in_ball(rng, 0.5));
  check_mesh(tessellate(SschView{many, 0.02}), many, 0.02, {}, rng);
}

TEST(Tessellate, RejectsBadInput) {
  const Vec3 p(0, 0, 0);
  const std::span<const Vec3> one(&p, 1);
  EXPECT_THROW(tessellate(SschView{{}, 0.1}), Error);
  EXPECT_THROW(tessellate(SschView{one, -0.1}), Error);
  EXPECT_THROW(tessellate(SschView{one, std::nan("")}), Error);
  EXPECT_THROW(tessellate(SschView{one, 0.1}, {3}), Error);
  const Vec3 bad(0, std::numeric_limits<double>::infinity(), 0);
  EXPECT_THROW(tessellate(SschView{std::span<const Vec3>(&bad, 1), 0.1}), Error);
  EXPECT_THROW(tessellation_tolerance(0.1, {2}), Error);
  EXPECT_EQ(tessellation_tolerance(0.0, {}), 0.0);
}

}  // namespace
}  // namespace kinsweep::viz
