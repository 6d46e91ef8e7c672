// SSCH fitting: every input vertex lies inside the fitted SSCH (certified distance on a
// subsample, the library's exact distance on all), at most N points, the radius does not
// grow with N, degenerate inputs work and bad inputs throw. Figures: docs/fitting.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/fitting/fit.hpp"
#include "kinsweep/fitting/mesh_hull.hpp"
#include "kinsweep/geometry/primitives.hpp"
#include "kinsweep/fitting/ssch_volume.hpp"
#include "kinsweep/io/urdf_import.hpp"
#include "support/containment.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

/// Checks containment of every vertex: point_hull_distance on all, the independent
/// certified upper bound (testing::ssch_excess) on an evenly spaced subsample.
/// Returns the worst certified excess (<= 0 means inside).
double check_contains(const FitResult& fit, const std::vector<Vec3>& vertices, std::size_t subsample) {
  const SschView v = fit.ssch.view();
  for (const Vec3& x : vertices) {
    EXPECT_LE(point_hull_distance(fit.ssch.points, x), fit.ssch.radius);
  }
  double worst = -std::numeric_limits<double>::infinity();
  const std::size_t stride = std::max<std::size_t>(1, vertices.size() / std::max<std::size_t>(1, subsample));
  for (std::size_t i = 0; i < vertices.size(); i += stride) {
    const double e = testing::ssch_excess(v, vertices[i]);
    EXPECT_LE(e, 0.0) << "vertex " << i;
    worst = std::max(worst, e);
  }
  return worst;
}

std::vector<Vec3> random_cloud(int kind, int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    Vec3 p;
    switch (kind) {
      case 0: p = Vec3(g(rng), g(rng), g(rng)); break;                       // Gaussian
      case 1: p = Vec3(u(rng), u(rng), u(rng)); break;                       // cube
      case 2: p = Vec3(g(rng), g(rng), g(rng)).normalized(); break;          // sphere surface
      default: p = Vec3(0.3 * g(rng), 0.05 * g(rng), 0.1 * g(rng)) + Vec3(1, 2, 3); break;  // offset ellipsoid
    }
    pts.push_back(p);
  }
  return pts;
}

struct MeshCase {
  std::string name;
  std::vector<Vec3> vertices;
};

/// The mesh collision elements of a URDF, read through the importer (scale applied).
std::vector<MeshCase> urdf_meshes(const std::string& urdf, const std::vector<std::string>& links) {
  std::vector<MeshCase> out;
  for (const UrdfCollision& c : read_urdf_collisions(urdf)) {
    if (c.shape != UrdfCollision::Shape::Mesh) continue;
    if (std::find(links.begin(), links.end(), c.link) == links.end()) continue;
    MeshCase m{c.body, load_mesh_vertices(c.mesh_file)};
    for (Vec3& v : m.vertices) v = v.cwiseProduct(c.mesh_scale);
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<MeshCase> test_meshes() {
  std::vector<MeshCase> all = urdf_meshes(std::string(KINSWEEP_TEST_DATA) + "/panda/panda.urdf",
                                          {"panda_link1", "panda_link4", "panda_link7", "panda_hand"});
  for (MeshCase& m : urdf_meshes(std::string(KINSWEEP_TEST_DATA) + "/ur5/ur5.urdf",
                                 {"shoulder_link", "upper_arm_link", "wrist_3_link"}))
    all.push_back(std::move(m));
  return all;
}

TEST(Fit, RandomCloudsAreContainedWithAtMostNPoints) {
  std::mt19937_64 rng(11);
  double worst = -1e300;
  int fits = 0;
  for (int kind = 0; kind < 4; ++kind) {
    const std::vector<Vec3> cloud = random_cloud(kind, 400, rng);
    for (int n : {1, 4, 8, 12, 16}) {
      for (FitOptions::Method method : {FitOptions::Method::Greedy, FitOptions::Method::Directions}) {
        FitOptions o;
        o.max_points = n;
        o.method = method;
        o.volume_samples = 2000;
        const FitResult fit = fit_ssch(cloud, o);
        EXPECT_LE(fit.ssch.points.size(), std::size_t(n));
        EXPECT_GE(fit.ssch.points.size(), 1u);
        EXPECT_LE(fit.max_excess_before_growth, 1e-12);
        worst = std::max(worst, check_contains(fit, cloud, 100));
        // The SSCH contains the hull, so its volume is not smaller (up to MC noise).
        if (fit.hull_volume > 0) EXPECT_GT(fit.ssch_volume_estimate, 0.9 * fit.hull_volume);
        ++fits;
      }
    }
  }
  std::printf("%d fits of random clouds, worst certified excess %.3g\n", fits, worst);
}

TEST(Fit, RadiusDoesNotGrowWithNWithoutVolumeDescent) {
  std::mt19937_64 rng(5);
  for (int kind = 0; kind < 4; ++kind) {
    const std::vector<Vec3> cloud = random_cloud(kind, 300, rng);
    for (int passes : {0, 3}) {
      double previous = std::numeric_limits<double>::infinity();
      for (int n = 2; n <= 20; n += 2) {
        FitOptions o;
        o.max_points = n;
        o.descend_volume = false;
        o.improvement_passes = passes;
        o.volume_samples = 0;
        const double r = fit_ssch(cloud, o).ssch.radius;
        EXPECT_LE(r, previous) << "kind " << kind << " passes " << passes << " N " << n;
        previous = r;
      }
    }
  }
}

/// Every box and cylinder collision element of the bundled robots, in its link frame
/// (turned and offset as the URDF places it), one per distinct shape and pose.
std::vector<MeshCase> primitive_cases() {
  std::vector<MeshCase> out;
  for (const char* urdf : {"justin_like/justin_like.urdf", "panda/panda.urdf", "panda/panda_primitives.urdf",
                           "ur5/ur5.urdf", "stretch/stretch_re2.urdf", "talos/talos.urdf"}) {
    for (const UrdfCollision& c : read_urdf_collisions(std::string(KINSWEEP_TEST_DATA) + "/" + urdf)) {
      if (c.shape != UrdfCollision::Shape::Box && c.shape != UrdfCollision::Shape::Cylinder) continue;
      MeshCase m{std::string(c.shape == UrdfCollision::Shape::Box ? "box " : "cylinder ") + c.body,
                 collision_ssch(c).points};
      const bool seen = std::any_of(out.begin(), out.end(), [&](const MeshCase& o) { return o.vertices == m.vertices; });
      if (!seen) out.push_back(std::move(m));
    }
  }
  return out;
}

/// Samples of conv(vertices): a third the vertices themselves, a third near the hull's
/// surface (convex combinations of the three most extreme vertices along a random
/// direction), a third inside (random convex combinations).
std::vector<Vec3> hull_samples(const std::vector<Vec3>& vertices, int count, testing::Rng& rng) {
  std::vector<Vec3> out;
  std::vector<std::size_t> order(vertices.size());
  for (int s = 0; s < count; ++s) {
    Ssch part;
    if (s % 3 == 0) {
      part.points = {vertices[rng() % vertices.size()]};
    } else if (s % 3 == 1) {
      const Vec3 u = testing::random_unit(rng);
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      const std::size_t k = std::min<std::size_t>(3, vertices.size());
      std::partial_sort(order.begin(), order.begin() + k, order.end(),
                        [&](std::size_t a, std::size_t b) { return u.dot(vertices[a]) > u.dot(vertices[b]); });
      for (std::size_t i = 0; i < k; ++i) part.points.push_back(vertices[order[i]]);
    } else {
      part.points = vertices;
    }
    Ssch inner = part;
    if (s % 3 == 2) {  // a random convex combination of all, not only near a vertex
      std::vector<double> w(inner.points.size());
      double sum = 0.0;
      for (double& x : w) sum += (x = -std::log(testing::uniform(rng, 1e-12, 1.0)));
      Vec3 p = Vec3::Zero();
      for (std::size_t i = 0; i < w.size(); ++i) p += (w[i] / sum) * inner.points[i];
      out.push_back(p);
    } else {
      out.push_back(testing::sample_body_point(rng, inner));
    }
  }
  return out;
}

/// Certified containment of the samples; returns the largest excess relative to the
/// shape's size (<= 0 inside; near 0 when the samples reach the SSCH's boundary).
double sampled_excess(const FitResult& fit, const std::vector<Vec3>& samples, double size, int* near_boundary) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const Vec3& x : samples) {
    const double e = testing::ssch_excess(fit.ssch.view(), x);
    EXPECT_LE(e, 0.0);
    worst = std::max(worst, e / size);
    if (e > -0.01 * size) ++*near_boundary;
  }
  return worst;
}

/// Volume targets: at N = 4 a box or cylinder is within 2 times its hull, except boxes
/// whose shortest side is more than half the longest: four points can only make a
/// rounded slab or a tetrahedron, and for a cube the best found is 2.44 (2.5 asserted).
/// At N = 8, within 1.3.
/// Non-vacuous: the samples reach the boundary (every fit is tight at some vertex).
void expect_boundary_reached(double worst, int near, int samples, const std::string& what) {
  EXPECT_GT(worst, -1e-6);
  EXPECT_GT(near, samples / 50);
  std::printf("%s, %d samples, %d within 1%% of the boundary, worst excess %.3g of the size\n", what.c_str(), samples,
              near, worst);
}

TEST(Fit, PrimitivesMeetTheVolumeTargets) {
  const std::vector<MeshCase> cases = primitive_cases();
  ASSERT_GE(cases.size(), 20u);
  testing::Rng rng(21);
  int near = 0, samples = 0;
  double worst = -1e300;
  for (const MeshCase& m : cases) {
    Vec3 lo = m.vertices[0], hi = m.vertices[0];
    for (const Vec3& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    const double size = (hi - lo).norm();
    const std::vector<Vec3> x = hull_samples(m.vertices, 600, rng);
    const Vec3 side = hi - lo;
    const bool chunky_box = m.name.starts_with("box") && side.minCoeff() > 0.5 * side.maxCoeff();
    for (const auto& [n, target] : {std::pair{4, chunky_box ? 2.5 : 2.0}, std::pair{8, 1.3}}) {
      FitOptions o;
      o.max_points = n;
      o.volume_samples = 0;
      const FitResult fit = fit_ssch(m.vertices, o);
      EXPECT_LE(fit.ssch.points.size(), std::size_t(n)) << m.name;
      const double ratio = fit.ssch_volume / fit.hull_volume;
      EXPECT_LE(ratio, target) << m.name << " N " << n;
      EXPECT_NEAR(fit.ssch_volume, ssch_volume(fit.ssch.points, fit.ssch.radius), 1e-12);
      worst = std::max(worst, sampled_excess(fit, x, size, &near));
      samples += static_cast<int>(x.size());
    }
  }
  expect_boundary_reached(worst, near, samples, std::to_string(cases.size()) + " primitives");
}

TEST(Fit, VolumeDescentContainsSampledMeshPoints) {
  const std::vector<MeshCase> meshes = test_meshes();
  testing::Rng rng(8);
  int near = 0, samples = 0;
  double worst = -1e300;
  for (const MeshCase& m : meshes) {
    const std::vector<Vec3> hull = hull_ssch(m.vertices).points;
    Vec3 lo = hull[0], hi = hull[0];
    for (const Vec3& v : hull) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    const std::vector<Vec3> x = hull_samples(hull, 900, rng);
    FitOptions o;
    o.max_points = 4;
    o.volume_samples = 0;
    const FitResult fit = fit_ssch(m.vertices, o);
    for (const Vec3& v : m.vertices) EXPECT_LE(point_hull_distance(fit.ssch.points, v), fit.ssch.radius) << m.name;
    worst = std::max(worst, sampled_excess(fit, x, (hi - lo).norm(), &near));
    samples += static_cast<int>(x.size());
  }
  expect_boundary_reached(worst, near, samples, std::to_string(meshes.size()) + " meshes at N = 4");
}

/// The descent stops in local optima that differ with N, so the volume is not monotone
/// in N; on these clouds it grows by at most 3% (10% asserted) from one N to the next.
TEST(Fit, VolumeDoesNotGrowMuchWithN) {
  std::mt19937_64 rng(5);
  double worst = 0.0;
  for (int kind = 0; kind < 4; ++kind) {
    const std::vector<Vec3> cloud = random_cloud(kind, 300, rng);
    double previous = std::numeric_limits<double>::infinity();
    for (int n = 2; n <= 12; n += 2) {
      FitOptions o;
      o.max_points = n;
      o.volume_samples = 0;
      const double v = fit_ssch(cloud, o).ssch_volume;
      EXPECT_LE(v, 1.10 * previous) << "kind " << kind << " N " << n;
      if (std::isfinite(previous)) worst = std::max(worst, v / previous - 1.0);
      previous = std::min(previous, v);
    }
  }
  std::printf("largest growth of the volume with N: %.1f%%\n", 100.0 * worst);
}

TEST(Fit, RealMeshesAreContained) {
  const std::vector<MeshCase> meshes = test_meshes();
  ASSERT_GE(meshes.size(), 5u);
  for (const MeshCase& m : meshes) {
    double previous = std::numeric_limits<double>::infinity();
    for (int n : {8, 12, 16}) {
      FitOptions o;
      o.max_points = n;
      o.volume_samples = 0;
      const FitResult fit = fit_ssch(m.vertices, o);
      EXPECT_LE(fit.ssch.points.size(), std::size_t(n)) << m.name;
      const double worst = check_contains(fit, m.vertices, 300);
      EXPECT_LE(fit.ssch_volume, 1.2 * previous) << m.name << " N " << n;  // not monotone: docs/fitting.md
      previous = std::min(previous, fit.ssch_volume);
      std::printf("%-16s N=%2d  %6zu vertices  r = %.4f m  worst certified excess %.3g m\n", m.name.c_str(), n,
                  m.vertices.size(), fit.ssch.radius, worst);
    }
  }
}

TEST(Fit, DegenerateInputs) {
  {  // one point, repeated
    const std::vector<Vec3> p(3, Vec3(0.1, -0.2, 0.3));
    const FitResult fit = fit_ssch(p);
    EXPECT_EQ(fit.ssch.points.size(), 1u);
    EXPECT_LE(fit.ssch.radius, 1e-9);
    check_contains(fit, p, 10);
  }
  {  // two points
    const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 2, 3)};
    for (int n : {1, 2, 12}) {
      FitOptions o;
      o.max_points = n;
      const FitResult fit = fit_ssch(p, o);
      EXPECT_LE(fit.ssch.points.size(), std::size_t(n));
      if (n >= 2) EXPECT_LE(fit.ssch.radius, 1e-8);
      check_contains(fit, p, 10);
    }
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  {  // collinear
    std::vector<Vec3> p;
    for (int i = 0; i < 200; ++i) p.push_back(Vec3(1, 1, 1) + u(rng) * Vec3(0.3, -0.2, 0.5));
    const FitResult fit = fit_ssch(p, FitOptions{.max_points = 4});
    EXPECT_LE(fit.ssch.points.size(), 4u);
    EXPECT_LE(fit.ssch.radius, 1e-8);
    check_contains(fit, p, 200);
  }
  {  // a flat mesh: a zero-length cylinder (an octagon), turned, at N = 1..4
    Ssch disc = cylinder_ssch(0.1, 0.0);
    const Isometry X(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
    for (Vec3& v : disc.points) v = X * v + Vec3(0.2, -0.1, 0.4);
    for (int n : {1, 2, 3, 4}) {
      FitOptions o;
      o.max_points = n;
      const FitResult fit = fit_ssch(disc.points, o);
      EXPECT_LE(fit.ssch.points.size(), std::size_t(n));
      EXPECT_LE(fit.ssch.radius, 0.11);  // never worse than the disc's circumscribed sphere
      check_contains(fit, disc.points, 8);
    }
  }
  {  // coplanar (tilted plane), N below and above the hull size
    std::vector<Vec3> p;
    const Vec3 a(1, 0.2, -0.3), b(0.1, 1, 0.4);
    for (int i = 0; i < 300; ++i) p.push_back(u(rng) * a + u(rng) * b);
    for (int n : {3, 6, 64}) {
      FitOptions o;
      o.max_points = n;
      const FitResult fit = fit_ssch(p, o);
      EXPECT_LE(fit.ssch.points.size(), std::size_t(n));
      check_contains(fit, p, 300);
    }
  }
}

TEST(Fit, InputErrorsThrow) {
  EXPECT_THROW(fit_ssch(std::vector<Vec3>{}), Error);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit_ssch(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(nan, 0, 0)}), Error);
  try {  // the message names the vertex
    fit_ssch(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, nan, 0)});
    ADD_FAILURE() << "no throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 2 of 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_ssch(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(0, std::numeric_limits<double>::infinity(), 0)}),
               Error);
  EXPECT_THROW(fit_ssch(std::vector<Vec3>{Vec3(0, 0, 0)}, FitOptions{.max_points = 0}), Error);
}

/// The figures of docs/fitting.md: radius, volume ratio and time for the volume descent,
/// the radius-only greedy fit and the directions.
TEST(Fit, FiguresTable) {
  const std::vector<MeshCase> meshes = test_meshes();
  std::printf("| mesh | hull pts | N | volume descent r [mm] | vol ratio | ms | greedy radius r [mm] | vol ratio | ms "
              "| directions r [mm] | vol ratio | ms |\n");
  double worst_excess = -1e300;
  for (const MeshCase& m : meshes) {
    const std::size_t hull_points = hull_ssch(m.vertices).points.size();
    for (int n : {4, 8, 12, 16}) {
      double r[3], ratio[3], ms[3];
      for (int k = 0; k < 3; ++k) {
        FitOptions o;
        o.max_points = n;
        o.method = k < 2 ? FitOptions::Method::Greedy : FitOptions::Method::Directions;
        o.descend_volume = k == 0;
        o.volume_samples = 0;
        const auto t0 = std::chrono::steady_clock::now();
        const FitResult timed = fit_ssch(m.vertices, o);
        ms[k] = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        o.volume_samples = 20000;
        const FitResult fit = fit_ssch(m.vertices, o);
        EXPECT_EQ(fit.ssch.radius, timed.ssch.radius);
        worst_excess = std::max(worst_excess, fit.max_excess_before_growth);
        r[k] = 1000.0 * fit.ssch.radius;
        ratio[k] = fit.ssch_volume_estimate / fit.hull_volume;
      }
      std::printf("| %s | %zu | %d | %.2f | %.2f | %.1f | %.2f | %.2f | %.1f | %.2f | %.2f | %.1f |\n", m.name.c_str(),
                  hull_points, n, r[0], ratio[0], ms[0], r[1], ratio[1], ms[1], r[2], ratio[2], ms[2]);
    }
  }
  std::printf("worst max_excess_before_growth %.3g m\n", worst_excess);
}

}  // namespace
}  // namespace kinsweep
