// URDF import: structure against MANIFEST.json, the planar expansion, mimic inputs,
// mesh SSCHs against the raw assimp vertices (scale, mirroring, origin), and errors.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/fitting/mesh_hull.hpp"
#include "kinsweep/io/urdf_import.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

/// d(x, conv(points)) - r with the library's exact reference distance (Wolfe, long double).
double excess(const Ssch& s, const Vec3& x) {
  return reference_point_hull_distance(s.points, x).distance - s.radius;
}

namespace fs = std::filesystem;

std::string data(const std::string& rel) { return std::string(KINSWEEP_TEST_DATA) + "/" + rel; }

using testing::error_of;
using testing::TempDir;

const char* kTinyHeader = R"(<?xml version="1.0"?>
<robot name="tiny">
  <link name="base"/>
  <link name="arm"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
)";

std::string tiny_urdf(const std::string& joint) { return std::string(kTinyHeader) + joint + "</robot>\n"; }

const char* kRevolute = R"(  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 2"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)";

// ---------------------------------------------------------------------------------

TEST(UrdfImport, EveryManifestModelMatchesItsCounts) {
  std::ifstream in(data("MANIFEST.json"));
  const nlohmann::json manifest = nlohmann::json::parse(in);
  ASSERT_EQ(manifest.size(), 5u);
  for (const auto& entry : manifest) {
    const std::string file = data(entry["folder"].get<std::string>() + "/" + entry["urdf"].get<std::string>());
    SCOPED_TRACE(file);
    const Model model = load_urdf(file);
    int urdf_joints = 0, moving = 0;
    for (const auto& [type, count] : entry["joints"].items()) {
      urdf_joints += count.get<int>();
      if (type != "fixed") moving += count.get<int>();
    }
    const int mimic = entry["mimic"].get<int>();
    // No planar or floating joints in these models: one frame per link, one
    // abstract joint per URDF joint, one input per non-mimic moving joint.
    EXPECT_EQ(static_cast<int>(model.frames().size()), entry["links"].get<int>());
    EXPECT_EQ(static_cast<int>(model.joints().size()), urdf_joints);
    EXPECT_EQ(static_cast<int>(model.inputs().size()), moving - mimic);
    EXPECT_EQ(static_cast<int>(model.bodies().size()), entry["collision_elems"].get<int>());

    std::set<int> body_frames;
    for (const Body& b : model.bodies()) body_frames.insert(b.frame);
    EXPECT_EQ(static_cast<int>(body_frames.size()), entry["links_with_collision"].get<int>());

    int driven_mimics = 0;
    for (const Input& input : model.inputs()) driven_mimics += static_cast<int>(input.joints.size()) - 1;
    EXPECT_EQ(driven_mimics, mimic);

    // Body naming: "<link>" for a single element, "<link>#k" otherwise.
    std::map<int, int> per_frame;
    for (const Body& b : model.bodies()) ++per_frame[b.frame];
    for (const Body& b : model.bodies()) {
      const std::string& link = model.frames()[static_cast<std::size_t>(b.frame)].name;
      if (per_frame[b.frame] == 1) {
        EXPECT_EQ(b.name, link);
      } else {
        EXPECT_EQ(b.name.rfind(link + "#", 0), 0u) << b.name;
      }
    }
    // Every moving joint has a unit axis and an operation of its kind.
    for (const Joint& j : model.joints()) {
      if (j.kind == JointKind::Fixed) continue;
      EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12) << j.name;
      ASSERT_NE(j.op, nullptr) << j.name;
      EXPECT_EQ(j.op->name(), j.kind == JointKind::Revolute ? "circ2" : "trans2") << j.name;
    }
  }
}

TEST(UrdfImport, PandaPrimitivesAndMimic) {
  const Model model = load_urdf(data("panda/panda_primitives.urdf"));
  // 39 collision elements on 11 links: several per link, all named "<link>#k".
  EXPECT_EQ(model.bodies().size(), 39u);
  const int finger = model.find_input("panda_finger_joint1");
  ASSERT_GE(finger, 0);
  const Input& input = model.inputs()[static_cast<std::size_t>(finger)];
  ASSERT_EQ(input.joints.size(), 2u);
  const Joint& mimic = model.joints()[static_cast<std::size_t>(input.joints[1])];
  EXPECT_EQ(mimic.name, "panda_finger_joint2");
  EXPECT_EQ(mimic.multiplier, 1.0);
  EXPECT_EQ(mimic.offset, 0.0);
  EXPECT_LT(model.find_input("panda_finger_joint2"), 0);
  ASSERT_TRUE(input.limits.has_value());
  EXPECT_EQ(input.braking.deceleration, 1.0);  // prismatic default
  const Input& j1 = model.inputs()[static_cast<std::size_t>(model.find_input("panda_joint1"))];
  EXPECT_EQ(j1.braking.deceleration, 10.0);  // revolute default
  ASSERT_TRUE(j1.limits.has_value());
  EXPECT_NEAR(j1.limits->lo, -2.8973, 1e-12);
  EXPECT_NEAR(j1.limits->hi, 2.8973, 1e-12);
}

TEST(UrdfImport, TalosMimicsAreDrivenByTheirMasters) {
  const Model model = load_urdf(data("talos/talos.urdf"));
  int mimics = 0;
  for (const Joint& j : model.joints()) {
    if (j.kind == JointKind::Fixed) continue;
    ASSERT_GE(j.input, 0) << j.name;
    const Input& in = model.inputs()[static_cast<std::size_t>(j.input)];
    if (in.name != j.name) {
      ++mimics;
      EXPECT_NE(in.joints.front(), model.find_joint(j.name));
    }
  }
  EXPECT_EQ(mimics, 12);
}

TEST(UrdfImport, JustinPlanarJointExpandsIntoThreeAbstractJoints) {
  const Model model = load_urdf(data("justin_like/justin_like.urdf"));
  EXPECT_EQ(model.frames().size(), 33u + 2u);  // 33 links + 2 intermediate frames
  EXPECT_EQ(model.joints().size(), 32u + 2u);
  EXPECT_EQ(model.inputs().size(), 21u);  // 20 revolute + 1 planar
  EXPECT_EQ(model.bodies().size(), 32u);

  const int loc = model.find_joint("vehicle/location");
  const int ori = model.find_joint("vehicle/orientation");
  const int veh = model.find_joint("vehicle/vehicle");
  ASSERT_GE(loc, 0);
  ASSERT_GE(ori, 0);
  ASSERT_GE(veh, 0);
  const auto J = [&](int j) -> const Joint& { return model.joints()[static_cast<std::size_t>(j)]; };
  const auto F = [&](int f) -> const Frame& { return model.frames()[static_cast<std::size_t>(f)]; };
  EXPECT_EQ(J(loc).kind, JointKind::Location);
  EXPECT_EQ(J(ori).kind, JointKind::Orientation);
  EXPECT_EQ(J(veh).kind, JointKind::Vehicle);
  EXPECT_EQ(F(J(loc).parent_frame).name, "world");
  EXPECT_EQ(F(J(loc).child_frame).name, "vehicle/location");
  EXPECT_EQ(F(J(ori).child_frame).name, "vehicle/orientation");
  EXPECT_EQ(F(J(veh).child_frame).name, "base_link");
  EXPECT_FALSE(F(J(loc).child_frame).is_link);
  EXPECT_FALSE(F(J(ori).child_frame).is_link);
  EXPECT_EQ(model.parent_link(model.find_frame("base_link")), model.find_frame("world"));
  EXPECT_EQ(J(loc).op->name(), "trans3d1");
  EXPECT_EQ(J(ori).op->name(), "rot3d1");
  EXPECT_EQ(J(veh).op->name(), "vehicle_circ:2");

  const int in = model.find_input("vehicle");
  ASSERT_GE(in, 0);
  const Input& planar = model.inputs()[static_cast<std::size_t>(in)];
  EXPECT_EQ(planar.kind, InputKind::Planar);
  EXPECT_EQ(planar.joints, (std::vector<JointIndex>{JointIndex(loc), JointIndex(ori), JointIndex(veh)}));

  // Bodies: the head sphere at its <origin>, the table box corners.
  const Body& head = model.bodies()[static_cast<std::size_t>(model.find_body("head"))];
  ASSERT_EQ(head.shape.points.size(), 1u);
  EXPECT_NEAR((head.shape.points[0] - Vec3(0.02, 0, 0.12)).norm(), 0.0, 1e-15);
  EXPECT_EQ(head.shape.radius, 0.12);
  const Body& table = model.bodies()[static_cast<std::size_t>(model.find_body("table"))];
  ASSERT_EQ(table.shape.points.size(), 8u);
  for (const Vec3& p : table.shape.points) {
    EXPECT_NEAR(std::abs(p.x()), 0.6, 1e-15);
    EXPECT_NEAR(std::abs(p.y()), 0.4, 1e-15);
    EXPECT_TRUE(std::abs(p.z()) < 1e-15 || std::abs(p.z() - 0.75) < 1e-15) << p.transpose();
  }
  // The wheel cylinder lies along y after its rpy = (π/2, 0, 0) origin.
  const Body& wheel = model.bodies()[static_cast<std::size_t>(model.find_body("wheel_0"))];
  EXPECT_EQ(wheel.shape.points.size(), 16u);
  for (const Vec3& p : wheel.shape.points) EXPECT_NEAR(std::abs(p.y()), 0.03, 1e-5) << p.transpose();
}

TEST(UrdfImport, OptionsSelectOperationsBrakingAndShapes) {
  UrdfImportOptions o;
  o.revolute_op = {.type = "circ1"};
  o.joint_ops["torso_j1"] = {.type = "circn", .n = 6};
  o.joint_ops["vehicle/vehicle"] = {.type = "vehicle_x"};
  o.planar.orientation = {.type = "rot3d4"};
  o.cylinder = {.kind = CylinderOptions::Kind::Capsule};
  o.revolute_braking.deceleration = 4.0;
  o.input_braking["neck_j1"] = JointBraking{.latency = 0.01, .deceleration = 2.0};
  o.input_vehicle_braking["vehicle"] = VehicleBraking{.latency = 0.02, .linear_deceleration = 0.5};
  const Model model = load_urdf(data("justin_like/justin_like.urdf"), o);
  const auto op = [&](const char* j) { return model.joints()[static_cast<std::size_t>(model.find_joint(j))].op->name(); };
  EXPECT_EQ(op("torso_j2"), "circ1");
  EXPECT_EQ(op("torso_j1"), "circn:6");
  EXPECT_EQ(op("vehicle/vehicle"), "vehicle_x");
  EXPECT_EQ(op("vehicle/orientation"), "rot3d4");
  const auto input = [&](const char* n) -> const Input& {
    return model.inputs()[static_cast<std::size_t>(model.find_input(n))];
  };
  EXPECT_EQ(input("torso_j2").braking.deceleration, 4.0);
  EXPECT_EQ(input("neck_j1").braking.deceleration, 2.0);
  EXPECT_EQ(input("neck_j1").braking.latency, 0.01);
  EXPECT_EQ(input("vehicle").vehicle_braking.linear_deceleration, 0.5);
  EXPECT_EQ(input("vehicle").vehicle_braking.latency, 0.02);
  const Body& wheel = model.bodies()[static_cast<std::size_t>(model.find_body("wheel_0"))];
  EXPECT_EQ(wheel.shape.points.size(), 2u);
  EXPECT_EQ(wheel.shape.radius, 0.08);

  // Holding the planar joint fixed leaves one fixed joint and no planar input.
  UrdfImportOptions fixed;
  fixed.planar.hold_fixed = true;
  const Model held = load_urdf(data("justin_like/justin_like.urdf"), fixed);
  EXPECT_EQ(held.joints().size(), 32u);
  EXPECT_EQ(held.inputs().size(), 20u);
  EXPECT_EQ(held.joints()[static_cast<std::size_t>(held.find_joint("vehicle"))].kind, JointKind::Fixed);

  // Typos in per-name options are errors.
  UrdfImportOptions typo;
  typo.joint_ops["torso_j9"] = {.type = "circ1"};
  EXPECT_NE(error_of([&] { load_urdf(data("justin_like/justin_like.urdf"), typo); }).find("torso_j9"),
            std::string::npos);
}

TEST(UrdfImport, FloatingJointExpandsIntoLocationAndOrientation) {
  TempDir dir("io_floating");
  const std::string file = dir.write("f.urdf", tiny_urdf(R"(  <joint name="free" type="floating"><parent link="base"/><child link="arm"/>
    <origin xyz="1 2 3" rpy="0 0 0"/></joint>
)"));
  const Model model = load_urdf(file);
  EXPECT_EQ(model.frames().size(), 3u);
  EXPECT_EQ(model.joints().size(), 2u);
  const Input& in = model.inputs()[static_cast<std::size_t>(model.find_input("free"))];
  EXPECT_EQ(in.kind, InputKind::Floating);
  ASSERT_EQ(in.joints.size(), 2u);
  const Joint& loc = model.joints()[static_cast<std::size_t>(in.joints[0])];
  EXPECT_EQ(loc.name, "free/location");
  EXPECT_EQ(loc.X_parent_joint.translation(), Vec3(1, 2, 3));
  EXPECT_EQ(model.joints()[static_cast<std::size_t>(in.joints[1])].kind, JointKind::Orientation);
}

TEST(UrdfImport, AxisIsNormalisedAndOriginApplied) {
  TempDir dir("io_axis");
  const Model model = load_urdf(dir.write("a.urdf", tiny_urdf(kRevolute)));
  const Joint& j = model.joints()[0];
  EXPECT_EQ(j.kind, JointKind::Revolute);
  EXPECT_EQ(j.axis, Vec3::UnitZ());
  EXPECT_EQ(j.X_parent_joint.translation(), Vec3(0, 0, 1));
  ASSERT_TRUE(j.limits.has_value());
  EXPECT_EQ(j.limits->lo, -1.0);
}

// ---------------------------------------------------------------------------------
// Meshes: every vertex of every collision mesh, after scale and origin, lies in its
// body's SSCH, and every SSCH point is such a vertex.

struct MeshStats {
  std::int64_t vertices = 0;
  std::int64_t bodies = 0;
  std::int64_t hull_points = 0;
  double worst_excess = -1e300;
};

MeshStats check_meshes(const std::string& urdf) {
  MeshStats stats;
  const Model model = load_urdf(urdf);
  std::map<std::string, std::vector<Vec3>> raw;
  for (const UrdfCollision& c : read_urdf_collisions(urdf)) {
    if (c.shape != UrdfCollision::Shape::Mesh) continue;
    if (!raw.count(c.mesh_file)) raw[c.mesh_file] = load_mesh_vertices(c.mesh_file);
    const int b = model.find_body(c.body);
    EXPECT_GE(b, 0) << c.body;
    if (b < 0) continue;
    const Ssch& shape = model.bodies()[static_cast<std::size_t>(b)].shape;
    EXPECT_EQ(shape.radius, 0.0) << c.body;
    // Independent reconstruction: scale each raw vertex, then the collision origin.
    std::vector<Vec3> expected;
    for (const Vec3& v : raw[c.mesh_file]) expected.push_back(c.X_link_geometry * v.cwiseProduct(c.mesh_scale));
    std::sort(expected.begin(), expected.end(), [](const Vec3& a, const Vec3& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
    for (const Vec3& p : expected) {
      const double e = excess(shape, p);
      stats.worst_excess = std::max(stats.worst_excess, e);
      EXPECT_LE(e, 1e-12) << c.body << " vertex " << p.transpose();
      ++stats.vertices;
    }
    for (const Vec3& q : shape.points) {
      double nearest = 1e300;
      for (const Vec3& p : expected) nearest = std::min(nearest, (p - q).norm());
      EXPECT_LE(nearest, 1e-12) << c.body << ": SSCH point " << q.transpose() << " is no mesh vertex";
    }
    EXPECT_LE(shape.points.size(), expected.size()) << c.body;
    stats.hull_points += static_cast<std::int64_t>(shape.points.size());
    ++stats.bodies;
  }
  return stats;
}

TEST(UrdfImport, MeshVerticesLieInTheirBodySsch) {
  for (const char* urdf : {"panda/panda.urdf", "ur5/ur5.urdf", "stretch/stretch_re2.urdf", "talos/talos.urdf"}) {
    const MeshStats s = check_meshes(data(urdf));
    std::printf("[ mesh    ] %-26s %3lld mesh bodies, %6lld distinct vertices, %5lld hull points, worst excess %.3g m\n",
                urdf, static_cast<long long>(s.bodies), static_cast<long long>(s.vertices),
                static_cast<long long>(s.hull_points), s.worst_excess);
    EXPECT_GT(s.bodies, 0);
  }
}

TEST(UrdfImport, TalosMirroredMeshesAreMirrored) {
  const std::string urdf = data("talos/talos.urdf");
  const Model model = load_urdf(urdf);
  int mirrored = 0;
  const auto collisions = read_urdf_collisions(urdf);
  for (const UrdfCollision& c : collisions) {
    if (c.shape != UrdfCollision::Shape::Mesh || c.mesh_scale != Vec3(1, -1, 1)) continue;
    ++mirrored;
    SCOPED_TRACE(c.body);
    const std::vector<Vec3> raw = load_mesh_vertices(c.mesh_file);
    // In the mesh frame, the SSCH points of the mirrored body are raw vertices with
    // y negated; their bounding box is the raw one reflected in y = 0.
    const Ssch& shape = model.bodies()[static_cast<std::size_t>(model.find_body(c.body))].shape;
    Eigen::AlignedBox3d raw_box, body_box;
    for (const Vec3& v : raw) raw_box.extend(v);
    for (const Vec3& q_link : shape.points) {
      const Vec3 q_mesh = c.X_link_geometry.inverse() * q_link;
      body_box.extend(q_mesh);
      const Vec3 unmirrored(q_mesh.x(), -q_mesh.y(), q_mesh.z());
      double nearest = 1e300;
      for (const Vec3& v : raw) nearest = std::min(nearest, (v - unmirrored).norm());
      EXPECT_LE(nearest, 1e-12);
    }
    EXPECT_NEAR(body_box.min().y(), -raw_box.max().y(), 1e-12);
    EXPECT_NEAR(body_box.max().y(), -raw_box.min().y(), 1e-12);
    EXPECT_NEAR(body_box.min().x(), raw_box.min().x(), 1e-12);
    EXPECT_NEAR(body_box.max().z(), raw_box.max().z(), 1e-12);
    // The twin on the other side uses the same file unmirrored: its mesh-frame points
    // are the mirror image of these.
    for (const UrdfCollision& twin : collisions) {
      if (twin.mesh_file != c.mesh_file || twin.mesh_scale != Vec3::Ones()) continue;
      const Ssch& other = model.bodies()[static_cast<std::size_t>(model.find_body(twin.body))].shape;
      ASSERT_EQ(other.points.size(), shape.points.size()) << twin.body;
      for (const Vec3& q_link : other.points) {
        const Vec3 q = twin.X_link_geometry.inverse() * q_link;
        const Vec3 mirrored_q(q.x(), -q.y(), q.z());
        double nearest = 1e300;
        for (const Vec3& p_link : shape.points) nearest = std::min(nearest, (c.X_link_geometry.inverse() * p_link - mirrored_q).norm());
        EXPECT_LE(nearest, 1e-12) << twin.body;
      }
    }
  }
  EXPECT_EQ(mirrored, 13);
}

TEST(UrdfImport, StretchNonUniformScale) {
  const std::string urdf = data("stretch/stretch_re2.urdf");
  int scaled = 0;
  for (const UrdfCollision& c : read_urdf_collisions(urdf)) {
    if (c.shape == UrdfCollision::Shape::Mesh && c.mesh_scale != Vec3::Ones()) {
      ++scaled;
      EXPECT_EQ(c.mesh_scale, Vec3(0.9, 1.0, 1.0)) << c.body;
    }
  }
  EXPECT_EQ(scaled, 2);  // the two gripper fingers; containment is checked above
}

TEST(UrdfImport, PackageUrisResolve) {
  TempDir dir("io_package");
  const std::string stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                          "endfacet\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\n"
                          "endfacet\nendsolid t\n";
  dir.write("my_pkg/meshes/t.stl", stl);
  const std::string robot = R"(<?xml version="1.0"?>
<robot name="p"><link name="base"><collision><geometry><mesh filename="package://my_pkg/meshes/t.stl" scale="2 2 2"/></geometry></collision></link></robot>
)";
  // Found as an ancestor folder named like the package.
  const std::string in_pkg = dir.write("my_pkg/urdf/p.urdf", robot);
  const Model a = load_urdf(in_pkg);
  ASSERT_EQ(a.bodies().size(), 1u);
  EXPECT_EQ(a.bodies()[0].shape.points.size(), 4u);
  // Found through package_paths, from a folder with no such package around it.
  TempDir other("io_package_other");
  const std::string elsewhere = other.write("p.urdf", robot);
  UrdfImportOptions o;
  o.package_paths["my_pkg"] = (dir.path / "my_pkg").string();
  EXPECT_EQ(load_urdf(elsewhere, o).bodies().size(), 1u);
  // Not found: the message names the URI and the link.
  const std::string msg = error_of([&] { load_urdf(elsewhere); });
  EXPECT_NE(msg.find("package://my_pkg/meshes/t.stl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("base"), std::string::npos) << msg;
}

// package:// found as ROS tools find it, on a tree laid out like ROS workspaces: the
// caller's map first, then ROS_PACKAGE_PATH, AMENT_PREFIX_PATH (share/NAME), then the
// nearest folder above the URDF whose package.xml names the package, whatever the
// folder is called (a clone of example-robot-data need not be).
TEST(UrdfImport, PackageUrisResolveLikeRosTools) {
  TempDir dir("io_ros_ws");
  const std::string stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                          "endfacet\nendsolid t\n";
  const std::string manifest = "<?xml version=\"1.0\"?>\n<package format=\"3\">\n  <name> robot_description </name>\n"
                               "  <version>1.0.0</version>\n</package>\n";
  const std::string robot = R"(<?xml version="1.0"?>
<robot name="r"><link name="base"><collision><geometry><mesh filename="package://robot_description/meshes/t.stl"/></geometry></collision></link></robot>
)";
  // A clone whose folder is not named after its package, with the URDF inside it.
  dir.write("my-clone/package.xml", manifest);
  dir.write("my-clone/meshes/t.stl", stl);
  const std::string in_clone = dir.write("my-clone/robots/urdf/r.urdf", robot);
  // The same package installed (ament) and in a source workspace (ROS_PACKAGE_PATH).
  dir.write("install/share/robot_description/meshes/t.stl", stl);
  dir.write("src/robot_description/meshes/t.stl", stl);
  dir.write("explicit/meshes/t.stl", stl);
  const std::string elsewhere = dir.write("elsewhere/r.urdf", robot);
  const auto resolved = [](const std::string& urdf, const UrdfImportOptions& o = {}) {
    const auto c = read_urdf_collisions(urdf, o);
    return c.size() == 1 ? std::filesystem::path(c[0].mesh_file).lexically_normal() : std::filesystem::path();
  };
  const auto at = [&](const std::string& rel) { return (dir.path / rel).lexically_normal(); };
  // Environment variables are restored at the end, whatever happens.
  struct Env {
    std::string name;
    std::optional<std::string> old;
    explicit Env(std::string n) : name(std::move(n)) {
      if (const char* v = std::getenv(name.c_str())) old = v;
      ::unsetenv(name.c_str());
    }
    ~Env() { old ? ::setenv(name.c_str(), old->c_str(), 1) : ::unsetenv(name.c_str()); }
  } ros("ROS_PACKAGE_PATH"), ament("AMENT_PREFIX_PATH");

  EXPECT_EQ(resolved(in_clone), at("my-clone/meshes/t.stl"));  // the package.xml above the URDF
  EXPECT_NE(error_of([&] { resolved(elsewhere); }).find("package://robot_description/meshes/t.stl"), std::string::npos);
  ::setenv("AMENT_PREFIX_PATH", (dir.path / "nothing").string().append(":").append((dir.path / "install").string()).c_str(), 1);
  EXPECT_EQ(resolved(elsewhere), at("install/share/robot_description/meshes/t.stl"));
  EXPECT_EQ(resolved(in_clone), at("install/share/robot_description/meshes/t.stl"));  // before the manifest
  ::setenv("ROS_PACKAGE_PATH", (dir.path / "src").string().c_str(), 1);
  EXPECT_EQ(resolved(elsewhere), at("src/robot_description/meshes/t.stl"));  // before ament
  UrdfImportOptions o;
  o.package_paths["robot_description"] = (dir.path / "explicit").string();
  EXPECT_EQ(resolved(elsewhere, o), at("explicit/meshes/t.stl"));  // the caller's map first
}

// ---------------------------------------------------------------------------------
// Errors name the file and the element.

TEST(UrdfImport, ErrorsNameFileAndElement) {
  TempDir dir("io_errors");
  struct Case {
    const char* label;
    std::string urdf;
    std::vector<std::string> expect;  // substrings of the message
  };
  const std::vector<Case> cases = {
      {"malformed", std::string(kTinyHeader) + "<joint name=\"j\" type=\"fixed\">", {"malformed XML"}},
      {"nan_origin",
       tiny_urdf(R"(<joint name="elbow" type="fixed"><parent link="base"/><child link="arm"/><origin xyz="0 nan 0"/></joint>)"),
       {"elbow", "non-finite", "xyz"}},
      {"bad_number",
       tiny_urdf(R"(<joint name="elbow" type="fixed"><parent link="base"/><child link="arm"/><origin rpy="0 x 0"/></joint>)"),
       {"elbow", "not a number"}},
      {"unknown_type",
       tiny_urdf(R"(<joint name="wrist" type="spherical"><parent link="base"/><child link="arm"/></joint>)"),
       {"wrist", "spherical"}},
      {"zero_axis",
       tiny_urdf(R"(<joint name="knee" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 0"/>
            <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)"),
       {"knee", "axis"}},
      {"inverted_limits",
       tiny_urdf(R"(<joint name="hip" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
            <limit lower="1" upper="-1" effort="1" velocity="1"/></joint>)"),
       {"hip", "lower"}},
      {"no_limit",
       tiny_urdf(R"(<joint name="slide" type="prismatic"><parent link="base"/><child link="arm"/><axis xyz="1 0 0"/></joint>)"),
       {"slide", "<limit>"}},
      {"planar_not_z",
       tiny_urdf(R"(<joint name="cart" type="planar"><parent link="base"/><child link="arm"/></joint>)"),
       {"cart", "+z"}},
      {"negative_radius",
       R"(<robot name="r"><link name="base"><collision><geometry><sphere radius="-1"/></geometry></collision></link></robot>)",
       {"base", "radius", ">= 0"}},
      {"missing_mesh",
       R"(<robot name="r"><link name="hand"><collision><geometry><mesh filename="meshes/nope.stl"/></geometry></collision></link></robot>)",
       {"hand", "nope.stl", "not found"}},
      {"unknown_parent",
       tiny_urdf(R"(<joint name="j" type="fixed"><parent link="ghost"/><child link="arm"/></joint>)"),
       {"joint 'j'", "<parent> names link 'ghost'"}},
  };
  for (const Case& c : cases) {
    const std::string file = dir.write(std::string(c.label) + ".urdf", c.urdf);
    const std::string msg = error_of([&] { load_urdf(file); });
    EXPECT_NE(msg.find(file), std::string::npos) << c.label << ": " << msg;
    for (const std::string& s : c.expect) EXPECT_NE(msg.find(s), std::string::npos) << c.label << ": " << msg;
  }
  EXPECT_NE(error_of([&] { load_urdf((dir.path / "absent.urdf").string()); }).find("absent.urdf"), std::string::npos);

  // Operation errors name the joint and the type.
  const std::string ok = dir.write("ok.urdf", tiny_urdf(kRevolute));
  UrdfImportOptions unknown;
  unknown.revolute_op = {.type = "circ7"};
  std::string msg = error_of([&] { load_urdf(ok, unknown); });
  EXPECT_NE(msg.find("shoulder"), std::string::npos) << msg;
  EXPECT_NE(msg.find("circ7"), std::string::npos) << msg;
  UrdfImportOptions wrong_kind;
  wrong_kind.joint_ops["shoulder"] = {.type = "trans2"};
  msg = error_of([&] { load_urdf(ok, wrong_kind); });
  EXPECT_NE(msg.find("shoulder"), std::string::npos) << msg;
  EXPECT_NE(msg.find("prismatic"), std::string::npos) << msg;
}

}  // namespace
}  // namespace kinsweep
