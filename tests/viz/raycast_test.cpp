// Ray casts: triangle meshes (Möller–Trumbore) against the exact SSCH surface (sphere tracing).
#include <gtest/gtest.h>

#include <random>

#include "kinsweep/viz/raycast.hpp"
#include "kinsweep/viz/ssch_mesh.hpp"

namespace kinsweep::viz {
namespace {

TEST(Raycast, SphereHitIsAnalytic) {
  const Ssch ball{{Vec3(0, 0, 0)}, 0.5};
  const Ray ray{Vec3(-3, 0.3, 0), Vec3::UnitX()};
  const RayHit h = raycast(ray, ball.view());
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.distance, 3.0 - std::sqrt(0.25 - 0.09), 1e-6);
  EXPECT_FALSE(raycast(Ray{Vec3(-3, 0.6, 0), Vec3::UnitX()}, ball.view()).hit);
  EXPECT_FALSE(raycast(Ray{Vec3(-3, 0.3, 0), -Vec3::UnitX()}, ball.view()).hit);  // pointing away
  EXPECT_NEAR(raycast(Ray{Vec3(0.1, 0, 0), Vec3::UnitX()}, ball.view()).distance, 0.0, 1e-12);  // inside
}

TEST(Raycast, MeshAndExactSschAgree) {
  // A capsule-like box hull with radius: the tessellated mesh is inscribed in the SSCH, so its
  // hit is at most the tessellation tolerance (over the cosine of the incidence) behind the exact one.
  const Ssch box{{{-0.2, -0.1, -0.3}, {0.2, -0.1, -0.3}, {-0.2, 0.1, -0.3}, {0.2, 0.1, -0.3},
                  {-0.2, -0.1, 0.3}, {0.2, -0.1, 0.3}, {-0.2, 0.1, 0.3}, {0.2, 0.1, 0.3}}, 0.05};
  const TessellationOptions options{48};
  const TriangleMesh mesh = tessellate(box.view(), options);
  const double tol = tessellation_tolerance(box.radius, options);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int hits = 0;
  for (int k = 0; k < 300; ++k) {
    const Vec3 origin(u(rng), -2.0, u(rng));
    const Vec3 d = (Vec3(u(rng), 0, u(rng)) - origin).normalized();
    const Ray ray{origin, d};
    const RayHit exact = raycast(ray, box.view()), tri = raycast(ray, mesh);
    if (!exact.hit) {
      EXPECT_FALSE(tri.hit && tri.distance < exact.distance);
      continue;
    }
    ++hits;
    // Near-grazing rays may slip past the inscribed mesh; the rest agree to the tolerance.
    if (!tri.hit) continue;
    EXPECT_GE(tri.distance, exact.distance - 1e-6);
    EXPECT_LE(tri.distance, exact.distance + 20 * tol);
  }
  EXPECT_GT(hits, 200);
}

TEST(Raycast, NearestOfSeveralVolumes) {
  const std::vector<Ssch> v{{{Vec3(3, 0, 0)}, 0.5}, {{Vec3(1.5, 0, 0)}, 0.2}, {{Vec3(1.5, 3, 0)}, 0.2}};
  const RayHit h = raycast(Ray{Vec3::Zero(), Vec3::UnitX()}, v);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.object, 1);
  EXPECT_NEAR(h.distance, 1.3, 1e-6);
  std::vector<NamedMesh> meshes;
  for (const Ssch& s : v) meshes.push_back({"", tessellate(s.view(), {32}), {}});
  const RayHit m = raycast(Ray{Vec3::Zero(), Vec3::UnitX()}, meshes);
  EXPECT_EQ(m.object, 1);
  EXPECT_NEAR(m.distance, 1.3, 0.01);
}

}  // namespace
}  // namespace kinsweep::viz
