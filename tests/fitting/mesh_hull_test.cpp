// Mesh hulls: qhull vertex sets contain every input point (exact reference distances),
// degenerate sets are covered by their radius, and assimp loading honours the file
// formats the URDF importer meets (STL, OBJ, DAE with units).
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/fitting/mesh_hull.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

/// d(x, conv(points)) - r with the library's exact reference distance (Wolfe, long double).
double excess(const Ssch& s, const Vec3& x) {
  return reference_point_hull_distance(s.points, x).distance - s.radius;
}

namespace fs = std::filesystem;
using testing::TempDir;

double worst_excess(const Ssch& s, const std::vector<Vec3>& points) {
  double worst = -1e300;
  for (const Vec3& p : points) worst = std::max(worst, excess(s, p));
  return worst;
}

bool is_subset(const std::vector<Vec3>& sub, const std::vector<Vec3>& set) {
  for (const Vec3& p : sub)
    if (std::find(set.begin(), set.end(), p) == set.end()) return false;
  return true;
}

TEST(MeshHull, RandomCloudsAreCoveredByTheirHullVertices) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::int64_t checked = 0;
  double worst = -1e300;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 10 + trial * 25;
    std::vector<Vec3> pts;
    const Vec3 scale(1.0, 0.5 + trial * 0.05, 2.0);
    for (int i = 0; i < n; ++i) pts.emplace_back(Vec3(g(rng), g(rng), g(rng)).cwiseProduct(scale));
    const Ssch s = hull_ssch(pts);
    EXPECT_EQ(s.radius, 0.0);
    EXPECT_TRUE(is_subset(s.points, pts));
    EXPECT_LT(s.points.size(), pts.size());
    worst = std::max(worst, worst_excess(s, pts));
    checked += n;
  }
  EXPECT_LE(worst, 1e-12);
  std::printf("[ hull     ] %lld random points in 40 clouds, worst excess %.3g\n", static_cast<long long>(checked), worst);
}

TEST(MeshHull, KeepsOnlyCornersOfASubdividedCubeAndDropsDuplicates) {
  std::vector<Vec3> pts;
  for (int x = 0; x <= 4; ++x)
    for (int y = 0; y <= 4; ++y)
      for (int z = 0; z <= 4; ++z) {
        pts.emplace_back(x * 0.25, y * 0.25, z * 0.25);
        pts.emplace_back(x * 0.25, y * 0.25, z * 0.25);  // every point twice
      }
  const Ssch s = hull_ssch(pts);
  EXPECT_EQ(s.points.size(), 8u);
  EXPECT_LE(worst_excess(s, pts), 1e-15);
}

TEST(MeshHull, DegenerateSetsAreCoveredByTheirRadius) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (double thickness : {0.0, 1e-13, 1e-8, 5e-5}) {
    std::vector<Vec3> planar, line;
    for (int i = 0; i < 100; ++i) {
      planar.push_back(R * Vec3(u(rng), u(rng), thickness * u(rng)) + Vec3(5, -3, 1));
      line.push_back(R * Vec3(3 * u(rng), thickness * u(rng), thickness * u(rng)));
    }
    const Ssch sp = hull_ssch(planar);
    EXPECT_LE(worst_excess(sp, planar), 1e-12) << thickness;
    EXPECT_LE(sp.radius, 2 * thickness + 1e-12) << thickness;  // extent 2·thickness
    EXPECT_LE(sp.points.size(), 100u);
    const Ssch sl = hull_ssch(line);
    EXPECT_LE(sl.points.size(), 2u);
    EXPECT_LE(worst_excess(sl, line), 1e-12) << thickness;
  }
  const std::vector<Vec3> one(5, Vec3(1, 2, 3));
  const Ssch single = hull_ssch(one);
  ASSERT_EQ(single.points.size(), 1u);
  EXPECT_EQ(single.radius, 0.0);
  EXPECT_THROW(hull_ssch(std::vector<Vec3>{}), Error);
  EXPECT_THROW(hull_ssch(std::vector<Vec3>{Vec3(NAN, 0, 0)}), Error);
}

// A unit cube's 8 corners in three formats.
const char* kObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 2 3 4\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

std::string collada(const char* unit_meter, const char* up_axis, const char* node_matrix) {
  return std::string(R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")") + unit_meter + R"("/><up_axis>)" + up_axis + R"(</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 1 0 0 0 2 0 0 0 3</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/><p>0 2 1 0 1 3 0 3 2 1 2 3</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s" name="s"><node id="n" name="n"><matrix>)" +
         node_matrix + R"(</matrix><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

Eigen::AlignedBox3d box_of(const std::vector<Vec3>& pts) {
  Eigen::AlignedBox3d b;
  for (const Vec3& p : pts) b.extend(p);
  return b;
}

TEST(MeshHull, LoadsObjAndHonoursScaleAndMirroring) {
  const TempDir dir("mesh_obj");
  const std::string obj = dir.write("cube.obj", kObj);
  const std::vector<Vec3> v = load_mesh_vertices(obj);
  EXPECT_GE(v.size(), 8u);
  EXPECT_EQ(box_of(v).min(), Vec3::Zero());
  EXPECT_EQ(box_of(v).max(), Vec3::Ones());
  const Ssch mirrored = mesh_ssch(obj, Vec3(2, -1, 0.5));
  ASSERT_EQ(mirrored.points.size(), 8u);
  Eigen::AlignedBox3d b;
  for (const Vec3& p : mirrored.points) b.extend(p);
  EXPECT_EQ(b.min(), Vec3(0, -1, 0));
  EXPECT_EQ(b.max(), Vec3(2, 0, 0.5));
}

TEST(MeshHull, ColladaUnitsAndNodeTransformsApplyButUpAxisDoesNot) {
  const TempDir dir("mesh_collada");
  const char* identity = "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1";
  // Millimetres: vertices scaled by 1e-3. Y_UP is ignored (ROS: z is up).
  const auto mm = box_of(load_mesh_vertices(dir.write("mm.dae", collada("0.001", "Y_UP", identity))));
  EXPECT_NEAR(mm.max().x(), 0.001, 1e-9);
  EXPECT_NEAR(mm.max().y(), 0.002, 1e-9);
  EXPECT_NEAR(mm.max().z(), 0.003, 1e-9);
  // A node translation moves the vertices.
  const auto moved =
      box_of(load_mesh_vertices(dir.write("t.dae", collada("1", "Z_UP", "1 0 0 10 0 1 0 0 0 0 1 0 0 0 0 1"))));
  EXPECT_NEAR(moved.min().x(), 10.0, 1e-6);
  EXPECT_NEAR(moved.max().z(), 3.0, 1e-6);
}

TEST(MeshHull, MissingOrUnreadableFilesAreErrors) {
  const TempDir dir("mesh_missing");
  const std::string missing = (dir.path / "nope.stl").string();
  try {
    load_mesh_vertices(missing);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.stl"), std::string::npos) << e.what();
  }
  const std::string junk = dir.write("junk.stl", "this is not a mesh");
  try {
    load_mesh_vertices(junk);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.stl"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kinsweep
