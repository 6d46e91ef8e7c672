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
#include "kinsweep/geometry/fit.hpp"
#include "kinsweep/geometry/mesh_hull.hpp"
#include "kinsweep/io/urdf_import.hpp"
#include "support/containment.hpp"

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

TEST(Fit, RadiusDoesNotGrowWithN) {
  std::mt19937_64 rng(5);
  for (int kind = 0; kind < 4; ++kind) {
    const std::vector<Vec3> cloud = random_cloud(kind, 300, rng);
    for (int passes : {0, 3}) {
      double previous = std::numeric_limits<double>::infinity();
      for (int n = 2; n <= 20; n += 2) {
        FitOptions o;
        o.max_points = n;
        o.improvement_passes = passes;
        o.volume_samples = 0;
        const double r = fit_ssch(cloud, o).ssch.radius;
        EXPECT_LE(r, previous) << "kind " << kind << " passes " << passes << " N " << n;
        previous = r;
      }
    }
  }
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
      EXPECT_LE(fit.ssch.radius, previous) << m.name << " N " << n;
      previous = fit.ssch.radius;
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
  EXPECT_THROW(fit_ssch(std::vector<Vec3>{Vec3(0, 0, 0), Vec3(0, std::numeric_limits<double>::infinity(), 0)}),
               Error);
  EXPECT_THROW(fit_ssch(std::vector<Vec3>{Vec3(0, 0, 0)}, FitOptions{.max_points = 0}), Error);
}

/// The figures of docs/fitting.md: radius, volume ratio and time for both methods.
TEST(Fit, FiguresTable) {
  const std::vector<MeshCase> meshes = test_meshes();
  std::printf("| mesh | hull pts | N | greedy r [mm] | vol ratio | ms | greedy, no improvement r [mm] | vol ratio | ms "
              "| directions r [mm] | vol ratio | ms |\n");
  double worst_excess = -1e300;
  for (const MeshCase& m : meshes) {
    const std::size_t hull_points = hull_ssch(m.vertices).points.size();
    for (int n : {8, 12, 16}) {
      double r[3], ratio[3], ms[3];
      for (int k = 0; k < 3; ++k) {
        FitOptions o;
        o.max_points = n;
        o.method = k < 2 ? FitOptions::Method::Greedy : FitOptions::Method::Directions;
        if (k == 1) o.improvement_passes = 0;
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
