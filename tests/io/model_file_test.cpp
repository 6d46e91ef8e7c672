// The YAML model file: the bundled example, a pure-YAML tree equal to the same URDF,
// URDF + overrides equal to the importer with the same options, mounting, explicit
// inputs, load_model dispatch and overrides, and errors naming file, line and key.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/model_file.hpp"
#include "kinsweep/io/urdf_import.hpp"
#include "support/scratch.hpp"

namespace kinsweep {
namespace {

namespace fs = std::filesystem;

std::string data(const std::string& rel) { return std::string(KINSWEEP_TEST_DATA) + "/" + rel; }
std::string source(const std::string& rel) { return std::string(KINSWEEP_SOURCE_DIR) + "/" + rel; }

using testing::error_of;
using testing::TempDir;

const Joint& joint(const Model& m, const std::string& name) {
  const int j = m.find_joint(name);
  EXPECT_GE(j, 0) << name;
  return m.joints()[static_cast<std::size_t>(j)];
}
const Input& input(const Model& m, const std::string& name) {
  const int i = m.find_input(name);
  EXPECT_GE(i, 0) << name;
  return m.inputs()[static_cast<std::size_t>(i)];
}
const Body& body(const Model& m, const std::string& name) {
  const int b = m.find_body(name);
  EXPECT_GE(b, 0) << name;
  return m.bodies()[static_cast<std::size_t>(b)];
}

/// Two models are the same tree: frames, joints, inputs, bodies and pairs.
void expect_same_model(const Model& a, const Model& b) {
  ASSERT_EQ(a.frames().size(), b.frames().size());
  for (std::size_t f = 0; f < a.frames().size(); ++f) {
    EXPECT_EQ(a.frames()[f].name, b.frames()[f].name);
    EXPECT_EQ(a.frames()[f].parent, b.frames()[f].parent);
    EXPECT_EQ(a.frames()[f].is_link, b.frames()[f].is_link);
  }
  ASSERT_EQ(a.joints().size(), b.joints().size());
  for (std::size_t j = 0; j < a.joints().size(); ++j) {
    const Joint &x = a.joints()[j], &y = b.joints()[j];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.parent_frame, y.parent_frame);
    EXPECT_EQ(x.child_frame, y.child_frame);
    EXPECT_TRUE(x.X_parent_joint.isApprox(y.X_parent_joint, 1e-12));
    EXPECT_TRUE(x.axis.isApprox(y.axis, 1e-15));
    EXPECT_EQ(x.limits.has_value(), y.limits.has_value());
    if (x.limits && y.limits) {
      EXPECT_EQ(x.limits->lo, y.limits->lo);
      EXPECT_EQ(x.limits->hi, y.limits->hi);
    }
    EXPECT_EQ(x.op ? x.op->name() : "", y.op ? y.op->name() : "");
    EXPECT_EQ(x.input, y.input);
    EXPECT_EQ(x.multiplier, y.multiplier);
    EXPECT_EQ(x.offset, y.offset);
  }
  ASSERT_EQ(a.inputs().size(), b.inputs().size());
  for (std::size_t i = 0; i < a.inputs().size(); ++i) {
    const Input &x = a.inputs()[i], &y = b.inputs()[i];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.joints, y.joints);
    EXPECT_EQ(x.limits.has_value(), y.limits.has_value());
    EXPECT_EQ(x.braking.deceleration, y.braking.deceleration);
    EXPECT_EQ(x.braking.latency, y.braking.latency);
    EXPECT_EQ(x.vehicle_braking.linear_deceleration, y.vehicle_braking.linear_deceleration);
    EXPECT_EQ(x.vehicle_braking.latency_linear_acceleration, y.vehicle_braking.latency_linear_acceleration);
    EXPECT_EQ(x.vehicle_braking.latency_angular_acceleration, y.vehicle_braking.latency_angular_acceleration);
    EXPECT_EQ(x.vehicle_braking.slip_speed, y.vehicle_braking.slip_speed);
  }
  ASSERT_EQ(a.bodies().size(), b.bodies().size());
  for (std::size_t k = 0; k < a.bodies().size(); ++k) {
    const Body &x = a.bodies()[k], &y = b.bodies()[k];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.frame, y.frame);
    EXPECT_EQ(x.shape.radius, y.shape.radius);
    ASSERT_EQ(x.shape.points.size(), y.shape.points.size());
    for (std::size_t p = 0; p < x.shape.points.size(); ++p)
      EXPECT_LE((x.shape.points[p] - y.shape.points[p]).norm(), 1e-12);
  }
  ASSERT_EQ(a.pairs().size(), b.pairs().size());
  for (std::size_t p = 0; p < a.pairs().size(); ++p) {
    EXPECT_EQ(a.pairs()[p].a, b.pairs()[p].a);
    EXPECT_EQ(a.pairs()[p].b, b.pairs()[p].b);
    EXPECT_EQ(a.pairs()[p].frame, b.pairs()[p].frame);
  }
  EXPECT_EQ(a.safety_distance(), b.safety_distance());
}

// ---------------------------------------------------------------------------------

TEST(ModelFile, BundledExampleLoadsAndIsTheDocumentedOne) {
  const std::string path = source("models/justin_like/justin_like.yaml");
  std::vector<std::string> warnings;
  const Model m = load_model_file(path, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(m.name(), "justin_like_demo");
  EXPECT_EQ(joint(m, "torso_j1").op->name(), "circ2");
  EXPECT_EQ(joint(m, "torso_j3").op->name(), "circ1");
  EXPECT_EQ(joint(m, "vehicle/vehicle").op->name(), "vehicle_circ:2");
  EXPECT_EQ(input(m, "torso_j1").braking.deceleration, 4.0);
  EXPECT_EQ(input(m, "torso_j1").braking.latency, 0.004);
  EXPECT_EQ(input(m, "torso_j1").braking.safety_factor, 2.0);
  EXPECT_EQ(input(m, "torso_j2").braking.deceleration, 8.0);
  EXPECT_EQ(input(m, "torso_j2").braking.position_uncertainty, 0.001);
  EXPECT_EQ(input(m, "vehicle").vehicle_braking.angular_deceleration, 1.5);
  EXPECT_EQ(input(m, "vehicle").vehicle_braking.latency, 0.004);
  EXPECT_EQ(input(m, "vehicle").vehicle_braking.safety_factor, 2.0);
  EXPECT_EQ(m.safety_distance(), 0.02);
  EXPECT_EQ(body(m, "camera").shape.radius, 0.02);
  EXPECT_GE(m.find_frame("camera"), 0);
  const Body& door = body(m, "door_frame");
  for (const Vec3& p : door.shape.points) EXPECT_NEAR(std::abs(p.y() + 2.0), 0.05, 1e-15);
  // Disabled environment pairs are not checked.
  for (const BodyPair& p : m.pairs()) {
    const std::string a = m.bodies()[static_cast<std::size_t>(p.a)].name, b = m.bodies()[static_cast<std::size_t>(p.b)].name;
    EXPECT_FALSE((a == "table" && b == "shelf") || (a == "shelf" && b == "table"));
  }
  EXPECT_EQ(m.bodies().size(), 32u + 3u);

  // docs/model-file.md shows this very file.
  std::ifstream in_doc(source("docs/model-file.md")), in_yaml(path);
  std::stringstream doc, yaml;
  doc << in_doc.rdbuf();
  yaml << in_yaml.rdbuf();
  EXPECT_NE(doc.str().find(yaml.str()), std::string::npos) << "docs/model-file.md does not contain the example verbatim";
}

const char* kCartUrdf = R"(<?xml version="1.0"?>
<robot name="cart">
  <link name="world"/>
  <link name="base"><collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.3 0.2"/></geometry></collision></link>
  <joint name="drive" type="planar"><parent link="world"/><child link="base"/><origin xyz="1 2 0" rpy="0 0 0.5"/><axis xyz="0 0 1"/></joint>
  <link name="upper"><collision><origin xyz="0 0 0.2" rpy="0.1 0.2 0.3"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0.1 0 0.2" rpy="0 0.3 0"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <link name="slider"><collision><geometry><sphere radius="0.04"/></geometry></collision></link>
  <joint name="extend" type="prismatic"><parent link="upper"/><child link="slider"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.3" effort="1" velocity="1"/></joint>
  <link name="finger"><collision><geometry><box size="0.01 0.02 0.03"/></geometry></collision></link>
  <joint name="finger_joint" type="prismatic"><parent link="slider"/><child link="finger"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.15" effort="1" velocity="1"/><mimic joint="extend" multiplier="0.5" offset="0.01"/></joint>
  <link name="tool">
    <collision><origin xyz="0 0 0.05" rpy="1.5707963267948966 0 0"/><geometry><box size="0.1 0.05 0.02"/></geometry></collision>
    <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <joint name="wrist" type="continuous"><parent link="slider"/><child link="tool"/><origin xyz="0 0 0.05"/><axis xyz="0 0 1"/></joint>
</robot>
)";

const char* kCartYaml = R"(version: 1
name: cart
root: world
joints:
  # Out of order on purpose: a joint may come before the one creating its parent.
  - {name: shoulder, type: revolute, parent: base, child: upper, origin: {xyz: [0.1, 0, 0.2], rpy: [0, 0.3, 0]},
     axis: [0, 1, 0], limits: [-2, 2]}
  - {name: drive, type: planar, parent: world, child: base, origin: {xyz: [1, 2, 0], rpy: [0, 0, 0.5]}}
  - {name: extend, type: prismatic, parent: upper, child: slider, origin: {xyz: [0, 0, 0.4]}, axis: [0, 0, 1],
     limits: [0, 0.3]}
  - name: finger_joint
    type: prismatic
    parent: slider
    child: finger
    axis: [1, 0, 0]
    limits: [0, 0.15]
    mimic: {joint: extend, multiplier: 0.5, offset: 0.01}
  - {name: wrist, type: continuous, parent: slider, child: tool, origin: {xyz: [0, 0, 0.05]}, axis: [0, 0, 1]}
bodies:
  - {name: base, frame: base, origin: {xyz: [0, 0, 0.1]}, box: [0.4, 0.3, 0.2]}
  - {name: upper, frame: upper, origin: {xyz: [0, 0, 0.2], rpy: [0.1, 0.2, 0.3]}, cylinder: {radius: 0.05, length: 0.4}}
  - {name: slider, frame: slider, sphere: 0.04}
  - {name: finger, frame: finger, box: [0.01, 0.02, 0.03]}
  - {name: "tool#0", frame: tool, origin: {xyz: [0, 0, 0.05], rpy: [1.5707963267948966, 0, 0]}, box: [0.1, 0.05, 0.02]}
  - {name: "tool#1", frame: tool, origin: {xyz: [0, 0, 0.1]}, sphere: 0.03}
)";

TEST(ModelFile, PureYamlTreeEqualsTheSameUrdf) {
  TempDir dir("yaml_pure");
  const Model from_urdf = load_model(dir.write("cart.urdf", kCartUrdf));
  const Model from_yaml = load_model(dir.write("cart.yaml", kCartYaml));
  expect_same_model(from_urdf, from_yaml);
  EXPECT_EQ(from_yaml.name(), "cart");
  EXPECT_EQ(input(from_yaml, "extend").joints.size(), 2u);
  EXPECT_EQ(joint(from_yaml, "finger_joint").multiplier, 0.5);
  EXPECT_EQ(joint(from_yaml, "finger_joint").offset, 0.01);
  EXPECT_EQ(input(from_yaml, "drive").kind, InputKind::Planar);
}

TEST(ModelFile, UrdfWithOverridesEqualsTheImporterWithTheSameOptions) {
  TempDir dir("yaml_overrides");
  dir.write("cart.urdf", kCartUrdf);
  const std::string yaml = dir.write("cart.yml", R"(urdf: cart.urdf
operations:
  revolute: {type: circn, n: 5}
  prismatic: trans1
  joints: {wrist: circ1, drive/orientation: rot3d4}
planar: {vehicle: "vehicle_circ_omni:3"}
cylinder: {kind: capsule}
braking:
  latency: 0.01
  revolute: {deceleration: 3}
  prismatic: {deceleration: 0.5, latency: 0.02}
  vehicle: {linear_deceleration: 0.7, latency_linear_acceleration: 0.4, latency_angular_acceleration: 0.6, slip_speed: 0.03}
  inputs: {wrist: {deceleration: 6}, drive: {angular_deceleration: 0.9}}
safety_distance: 0.05
pairs: {skip_adjacent: false, disable: [[base, tool]], allow: [[slider, finger]]}
)");
  UrdfImportOptions o;
  o.revolute_op = {.type = "circn", .n = 5};
  o.prismatic_op = {.type = "trans1"};
  o.joint_ops["wrist"] = {.type = "circ1"};
  o.joint_ops["drive/orientation"] = {.type = "rot3d4"};
  o.planar.vehicle = {.type = "vehicle_circ_omni", .L = 3};
  o.cylinder.kind = CylinderOptions::Kind::Capsule;
  o.revolute_braking = {.latency = 0.01, .deceleration = 3};
  o.prismatic_braking = {.latency = 0.02, .deceleration = 0.5};
  o.vehicle_braking = {.latency = 0.01,
                       .linear_deceleration = 0.7,
                       .latency_linear_acceleration = 0.4,
                       .latency_angular_acceleration = 0.6,
                       .slip_speed = 0.03};
  o.input_braking["wrist"] = {.latency = 0.01, .deceleration = 6};
  o.input_vehicle_braking["drive"] = {.latency = 0.01,
                                      .linear_deceleration = 0.7,
                                      .angular_deceleration = 0.9,
                                      .latency_linear_acceleration = 0.4,
                                      .latency_angular_acceleration = 0.6,
                                      .slip_speed = 0.03};
  ModelBuilder b = import_urdf(dir.path / "cart.urdf", o);
  b.set_safety_distance(0.05);
  PairFilter f;
  f.skip_adjacent = false;
  f.disabled = {{"base", "tool"}};
  f.allowed = {{"slider", "finger"}};
  b.set_pair_filter(f);
  const Model expected = b.build();
  const Model loaded = load_model(yaml);
  expect_same_model(expected, loaded);
  EXPECT_EQ(input(loaded, "drive").vehicle_braking.angular_deceleration, 0.9);
  EXPECT_EQ(input(loaded, "drive").vehicle_braking.latency_linear_acceleration, 0.4);
  EXPECT_EQ(input(loaded, "drive").vehicle_braking.latency_angular_acceleration, 0.6);
  EXPECT_EQ(input(loaded, "drive").vehicle_braking.slip_speed, 0.03);
  EXPECT_EQ(input(loaded, "wrist").braking.deceleration, 6.0);
  EXPECT_EQ(joint(loaded, "drive/vehicle").op->name(), "vehicle_circ_omni:3");
}

TEST(ModelFile, MountsAUrdfOnAVehicleAndGroupsExplicitInputs) {
  TempDir dir("yaml_mount");
  const std::string yaml = dir.write("ur5_on_base.yaml", R"(urdf: )" + data("ur5/ur5.urdf") + R"(
srdf: )" + data("ur5/ur5.srdf") + R"(
mount:
  root: map
  joint: {name: base, type: planar, origin: {xyz: [0, 0, 0.3]}}
joints:
  - {name: box/location, type: location, parent: map, child: box/location}
  - {name: box/orientation, type: orientation, parent: box/location, child: box}
  - {name: cam/location, type: location, parent: map, child: cam/location, origin: {xyz: [0, 0, 2]}}
  - {name: cam/orientation, type: orientation, parent: cam/location, child: cam/pose, op: rot3d4}
  - {name: cam/vehicle, type: vehicle, parent: cam/pose, child: cam, op: vehicle_x}
inputs:
  - {name: box, kind: floating, joints: [box/location, box/orientation]}
  - {name: cam, kind: planar, joints: [cam/location, cam/orientation, cam/vehicle]}
bodies:
  - {name: parcel, frame: box, box: [0.3, 0.2, 0.2]}
)");
  const Model m = load_model(yaml);
  EXPECT_EQ(m.frames()[0].name, "map");
  EXPECT_EQ(joint(m, "base/location").X_parent_joint.translation(), Vec3(0, 0, 0.3));
  EXPECT_EQ(m.frames()[static_cast<std::size_t>(joint(m, "base/vehicle").child_frame)].name, "world");
  EXPECT_EQ(input(m, "base").kind, InputKind::Planar);
  EXPECT_EQ(input(m, "box").kind, InputKind::Floating);
  EXPECT_EQ(input(m, "cam").joints.size(), 3u);
  EXPECT_EQ(joint(m, "cam/vehicle").op->name(), "vehicle_x");
  EXPECT_EQ(input(m, "shoulder_pan_joint").joints.size(), 1u);
  EXPECT_EQ(m.inputs().size(), 6u + 3u);
}

TEST(ModelFile, LoadModelDispatchesAndOverrides) {
  LoadOptions o;
  o.revolute_op = "circn:3";
  o.vehicle_op = "vehicle_x";
  o.joint_ops["torso_j1"] = "circ1";
  o.srdf = "";
  o.safety_distance = 0.1;
  const Model m = load_model(data("justin_like/justin_like.urdf"), o);
  EXPECT_EQ(joint(m, "torso_j2").op->name(), "circn:3");
  EXPECT_EQ(joint(m, "torso_j1").op->name(), "circ1");
  EXPECT_EQ(joint(m, "vehicle/vehicle").op->name(), "vehicle_x");
  EXPECT_EQ(m.safety_distance(), 0.1);

  const Model y = load_model(source("models/justin_like/justin_like.yaml"), o);
  EXPECT_EQ(joint(y, "torso_j2").op->name(), "circn:3");  // overrides the file's circ2
  EXPECT_EQ(y.safety_distance(), 0.1);

  LoadOptions with_srdf;
  with_srdf.srdf = data("panda/panda.srdf");
  EXPECT_LT(load_model(data("panda/panda.urdf"), with_srdf).pairs().size(),
            load_model(data("panda/panda.urdf")).pairs().size());

  LoadOptions bad;
  bad.joint_ops["no_such_joint"] = "circ1";
  EXPECT_NE(error_of([&] { load_model(data("panda/panda.urdf"), bad); }).find("no_such_joint"), std::string::npos);
  bad = {};
  bad.revolute_op = "circ9";
  EXPECT_NE(error_of([&] { load_model(data("panda/panda.urdf"), bad); }).find("circ9"), std::string::npos);
  EXPECT_NE(error_of([&] { load_model(data("MANIFEST.json")); }).find(".json"), std::string::npos);
}

// LoadOptions::package_paths serve a bare URDF and a model file's URDF alike, ahead of
// the file's own package_paths; a .xacro file is refused naming the xacro command.
TEST(ModelFile, PackagePathsFromTheCallerAndXacroFiles) {
  TempDir dir("yaml_packages");
  const std::string stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                          "endfacet\nendsolid t\n";
  dir.write("pkg_a/t.stl", stl);
  const std::string urdf = dir.write("r.urdf", R"(<?xml version="1.0"?>
<robot name="r"><link name="base"><collision><geometry><mesh filename="package://mine/t.stl"/></geometry></collision></link></robot>
)");
  const std::string yaml = dir.write("r.yaml", "urdf: r.urdf\npackage_paths: {mine: no_such_folder}\n");
  EXPECT_NE(error_of([&] { load_model(urdf); }).find("package://mine/t.stl"), std::string::npos);
  EXPECT_NE(error_of([&] { load_model(yaml); }).find("no_such_folder"), std::string::npos);
  LoadOptions o;
  o.package_paths["mine"] = (dir.path / "pkg_a").string();
  EXPECT_EQ(load_model(urdf, o).bodies().size(), 1u);
  EXPECT_EQ(load_model(yaml, o).bodies().size(), 1u);  // the caller's folder wins over the file's
  const std::string xacro = dir.write("robot.urdf.xacro", "<robot/>");
  const std::string msg = error_of([&] { load_model(xacro); });
  EXPECT_NE(msg.find("xacro " + xacro), std::string::npos) << msg;
}

// LoadOptions::hold_planar_fixed makes the fixed-base variant of a model file as of a URDF
// (kinsweep bench's "vehicle": false rows on a fitted model file).
TEST(ModelFile, HoldPlanarFixedAppliesToModelFiles) {
  const auto vehicles = [](const Model& m) {
    int n = 0;
    for (const Joint& j : m.joints()) n += j.kind == JointKind::Vehicle;
    return n;
  };
  LoadOptions fixed;
  fixed.hold_planar_fixed = true;
  const std::string yaml = source("models/justin_like/justin_like.yaml");
  EXPECT_EQ(vehicles(load_model(yaml)), 1);
  const Model held = load_model(yaml, fixed);
  EXPECT_EQ(vehicles(held), 0);
  EXPECT_EQ(held.inputs().size() + 1, load_model(yaml).inputs().size());  // the planar input is gone
  EXPECT_EQ(vehicles(load_model(data("justin_like/justin_like.urdf"), fixed)), 0);
}

TEST(ModelFile, ErrorsNameFileLineAndKey) {
  TempDir dir("yaml_errors");
  dir.write("cart.urdf", kCartUrdf);
  struct Case {
    const char* label;
    std::string yaml;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"malformed", "urdf: cart.urdf\noperations: [circ1\n", {"malformed YAML", "line"}},
      {"unknown_key", "urdf: cart.urdf\noperatons: {revolute: circ1}\n", {"operatons", ":2:", "unknown key"}},
      {"unknown_op", "urdf: cart.urdf\noperations:\n  joints: {shoulder: circ9}\n", {"operations.joints.shoulder", "circ9", ":3:"}},
      {"op_kind", "urdf: cart.urdf\noperations:\n  joints: {shoulder: trans2}\n", {"shoulder", "prismatic"}},
      {"unknown_joint_op", "urdf: cart.urdf\noperations:\n  joints: {elbow: circ1}\n", {"elbow", "unknown joint"}},
      {"nan", "root: w\nbodies:\n  - {name: b, frame: w, origin: {xyz: [0, .nan, 0]}, sphere: 1}\n",
       {"bodies.b.origin.xyz", "non-finite", ":3:"}},
      {"not_number", "urdf: cart.urdf\nsafety_distance: far\n", {"safety_distance", "not a number"}},
      {"negative", "urdf: cart.urdf\nsafety_distance: -1\n", {"safety_distance", ">= 0"}},
      {"unknown_parent", "root: w\njoints:\n  - {name: j, type: fixed, parent: nowhere, child: c}\n", {"nowhere", "parent"}},
      {"unknown_type", "root: w\njoints:\n  - {name: hinge, type: ball, parent: w, child: c}\n", {"hinge", "ball"}},
      {"missing_axis", "root: w\njoints:\n  - {name: hinge, type: revolute, parent: w, child: c}\n", {"hinge", "axis"}},
      {"missing_urdf", "urdf: nope.urdf\n", {"nope.urdf"}},
      {"loose_joint", "root: w\njoints:\n  - {name: loc, type: location, parent: w, child: c}\n", {"loc", "inputs"}},
      {"unknown_input_braking", "urdf: cart.urdf\nbraking: {inputs: {elbow: {deceleration: 1}}}\n", {"elbow", "unknown input"}},
      {"bad_deceleration", "urdf: cart.urdf\nbraking: {revolute: {deceleration: 0}}\n", {"braking.revolute.deceleration", "> 0"}},
      {"two_shapes", "root: w\nbodies:\n  - {name: b, frame: w, sphere: 1, box: [1, 1, 1]}\n", {"bodies.b", "exactly one"}},
      {"unknown_pair_name", "urdf: cart.urdf\npairs: {disable: [[base, ghost]]}\n", {"ghost", "pairs.disable"}},
      {"missing_mesh", "root: w\nbodies:\n  - {name: b, frame: w, mesh: meshes/none.stl}\n", {"bodies.b", "none.stl"}},
  };
  for (const Case& c : cases) {
    const std::string file = dir.write(std::string(c.label) + ".yaml", c.yaml);
    const std::string msg = error_of([&] { load_model(file); });
    EXPECT_NE(msg.find(file), std::string::npos) << c.label << ": " << msg;
    for (const std::string& s : c.expect) EXPECT_NE(msg.find(s), std::string::npos) << c.label << ": " << msg;
  }
}

// Loader errors carry their place as fields (ErrorContext), not only in the message.
TEST(ModelFile, ErrorsCarryFileLineKeyAndJointAsFields) {
  TempDir dir("error_context");
  const auto error = [](const std::string& path) -> Error {
    try {
      load_model(path);
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "no error from " << path;
    return Error("");
  };
  // An operation of another kind: the builder's error, placed at the joint's key.
  const std::string yaml = dir.write("bad.yaml", "root: w\njoints:\n  - {name: hinge, type: revolute, parent: w, child: c, axis: [0, 0, 1], op: trans2}\n");
  const Error y = error(yaml);
  EXPECT_EQ(y.context().file, yaml) << y.what();
  EXPECT_EQ(y.context().line, 3) << y.what();
  EXPECT_EQ(y.context().key, "joints.hinge") << y.what();
  EXPECT_EQ(y.context().joint, "hinge") << y.what();
  const std::string urdf = dir.write("bad.urdf", R"(<?xml version="1.0"?><robot name="r"><link name="a"/><link name="b"/>
    <joint name="hinge" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>)");
  const Error u = error(urdf);
  EXPECT_EQ(u.context().file, urdf) << u.what();
  EXPECT_EQ(u.context().joint, "hinge") << u.what();
  EXPECT_EQ(std::string(u.what()).find(urdf), 0u) << u.what();
  EXPECT_EQ(std::string(u.what()).find(urdf, 1), std::string::npos) << "the file named twice: " << u.what();
  // A URDF that a model file names: the model file's place, the URDF's error inside it.
  const std::string on_bad = dir.write("on_bad.yaml", "urdf: bad.urdf\n");
  const Error nested = error(on_bad);
  EXPECT_EQ(nested.context().file, on_bad) << nested.what();
  EXPECT_EQ(std::string(nested.what()).find(on_bad), 0u) << nested.what();
  EXPECT_NE(std::string(nested.what()).find(urdf), std::string::npos) << nested.what();
  EXPECT_NE(std::string(nested.what()).find("joint 'hinge'"), std::string::npos) << nested.what();
}

// Both loaders turn joints into inputs through one routine (src/io/input_sources.hpp):
// chains of mimics compose to their master alike, and a broken chain names the joint.
TEST(ModelFile, MimicChainsComposeAlikeInBothLoadersAndBrokenOnesNameTheJoint) {
  TempDir dir("mimic_chains");
  const auto urdf = [](const std::string& mimic_b, const std::string& mimic_c) {
    const std::string limit = R"(<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>)";
    return R"(<?xml version="1.0"?><robot name="m"><link name="w"/><link name="a"/><link name="b"/><link name="c"/><link name="f"/>
      <joint name="ja" type="revolute"><parent link="w"/><child link="a"/>)" + limit + R"(</joint>
      <joint name="jb" type="revolute"><parent link="a"/><child link="b"/>)" + limit + mimic_b + R"(</joint>
      <joint name="jc" type="revolute"><parent link="b"/><child link="c"/>)" + limit + mimic_c + R"(</joint>
      <joint name="jf" type="fixed"><parent link="w"/><child link="f"/></joint></robot>)";
  };
  const auto yaml = [](const std::string& mimic_b, const std::string& mimic_c) {
    return "root: w\njoints:\n"
           "  - {name: ja, type: revolute, parent: w, child: a, axis: [0, 0, 1], limits: [-1, 1]}\n"
           "  - {name: jb, type: revolute, parent: a, child: b, axis: [0, 0, 1], limits: [-1, 1]" + mimic_b + "}\n"
           "  - {name: jc, type: revolute, parent: b, child: c, axis: [0, 0, 1], limits: [-1, 1]" + mimic_c + "}\n"
           "  - {name: jf, type: fixed, parent: w, child: f}\n";
  };
  // jc = 2·jb + 0.1 and jb = 0.5·ja + 0.01, so jc = 1.0·ja + 0.12: one input drives all three.
  const Model from_urdf = load_model(dir.write("chain.urdf", urdf(R"(<mimic joint="ja" multiplier="0.5" offset="0.01"/>)",
                                                                  R"(<mimic joint="jb" multiplier="2" offset="0.1"/>)")));
  const Model from_yaml = load_model(dir.write("chain.yaml", yaml(", mimic: {joint: ja, multiplier: 0.5, offset: 0.01}",
                                                                  ", mimic: {joint: jb, multiplier: 2, offset: 0.1}")));
  for (const Model* m : {&from_urdf, &from_yaml}) {
    ASSERT_EQ(m->inputs().size(), 1u);
    EXPECT_EQ(input(*m, "ja").joints.size(), 3u);
    EXPECT_DOUBLE_EQ(joint(*m, "jc").multiplier, 1.0);
    EXPECT_DOUBLE_EQ(joint(*m, "jc").offset, 0.12);
    EXPECT_DOUBLE_EQ(joint(*m, "jb").offset, 0.01);
  }

  struct Case {
    std::string label, file;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"urdf_cycle", dir.write("cycle.urdf", urdf(R"(<mimic joint="jc"/>)", R"(<mimic joint="jb"/>)")), {"mimic cycle", "joint 'j"}},
      {"urdf_unknown", dir.write("unknown.urdf", urdf(R"(<mimic joint="ghost"/>)", "")), {"joint 'jb'", "ghost", "unknown joint"}},
      {"urdf_fixed", dir.write("fixed.urdf", urdf(R"(<mimic joint="jf"/>)", "")), {"joint 'jb'", "jf", "revolute, continuous or prismatic"}},
      {"yaml_cycle", dir.write("cycle.yaml", yaml(", mimic: {joint: jc}", ", mimic: {joint: jb}")), {"mimic cycle", "joints.j", ":"}},
      {"yaml_fixed", dir.write("fixed.yaml", yaml(", mimic: {joint: jf}", "")), {"joints.jb.mimic", "'jf'", ":4:"}},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of([&] { load_model(c.file); });
    EXPECT_NE(msg.find(c.file), std::string::npos) << c.label << ": " << msg;
    for (const std::string& e : c.expect) EXPECT_NE(msg.find(e), std::string::npos) << c.label << ": " << msg;
  }
}

// The Panda's hand is welded to link 7 through two fixed joints, and their primitive
// volumes overlap: without skipping, that pair alone would stop the robot in every
// posture. It is left out, and the loader names the two links once.
TEST(LoadModel, OverlappingRigidPairsAreLeftOutWithOneWarningPerLinkPair) {
  std::vector<std::string> warnings;
  LoadOptions options;
  options.warnings = &warnings;
  const Model m = load_model(data("panda/panda_primitives.urdf"), options);
  const int link7 = m.find_frame("panda_link7"), hand = m.find_frame("panda_hand");
  for (const BodyPair& p : m.pairs())
    EXPECT_FALSE(m.bodies()[p.a].frame == link7 && m.bodies()[p.b].frame == hand) << m.bodies()[p.a].name;
  int rigid_link7_hand = 0;
  for (const BodyPair& p : m.rigid_pairs())
    rigid_link7_hand += m.bodies()[p.a].frame == link7 && m.bodies()[p.b].frame == hand;
  EXPECT_GT(rigid_link7_hand, 0);
  int named = 0;
  for (const std::string& w : warnings)
    named += w.find("links 'panda_link7' and 'panda_hand'") != std::string::npos &&
             w.find("not checked") != std::string::npos;
  EXPECT_EQ(named, 1);
}

}  // namespace
}  // namespace kinsweep
