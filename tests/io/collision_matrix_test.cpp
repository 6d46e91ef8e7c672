// The collision matrix (MoveIt's Setup Assistant reasons) on hand-built chains whose
// answers are known by construction, its determinism, the SRDF round trip, errors, and
// the self-overlap warning of bare URDFs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "kinsweep/io/collision_matrix.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "support/scratch.hpp"

#include <nlohmann/json.hpp>

namespace kinsweep {
namespace {

using testing::error_of;
using testing::TempDir;

std::string data(const std::string& rel) { return std::string(KINSWEEP_TEST_DATA) + "/" + rel; }

// The bundled URDFs, their loader warnings (the Panda's hand inside link 7) kept off the log.
Model load(const std::string& rel, std::optional<std::string> srdf = std::nullopt) {
  std::vector<std::string> warnings;
  LoadOptions o;
  o.srdf = std::move(srdf);
  o.warnings = &warnings;
  return load_model(data(rel), o);
}

Ssch sphere(const Vec3& p_link, double r) { return Ssch{{p_link}, r}; }

Isometry at(double x, double y, double z) { return Isometry(Eigen::Translation3d(x, y, z)); }

void revolute(ModelBuilder& b, const std::string& name, const std::string& parent, const Isometry& X_parent_joint,
              const Vec3& axis, Interval limits) {
  b.add_joint({name, JointKind::Revolute, parent, name + "_link", X_parent_joint, axis, limits,
               make_operation(OperationSpec{"circ2"}, axis, limits)});
  b.add_input(name, InputKind::OneDof, {{name}}, limits);
}

// (link1, link2) -> reason, link names sorted as the matrix sorts them.
std::map<std::pair<std::string, std::string>, std::string> reasons(const CollisionMatrix& m) {
  std::map<std::pair<std::string, std::string>, std::string> out;
  for (const SrdfDisabledPair& p : m.disabled) out[{p.link1, p.link2}] = p.reason;
  return out;
}

CollisionMatrix matrix(const Model& model, int samples = 300, std::uint64_t seed = 1) {
  CollisionMatrixOptions o;
  o.samples = samples;
  o.seed = seed;
  return compute_collision_matrix(model, o);
}

// world -j1(z)-> j1_link -fixed-> flange (no body) -j2(y)-> j2_link -fixed-> tool.
// Bodies: small spheres along z; j2 swings j2_link and tool by at most `swing` rad.
Model chain(double swing) {
  ModelBuilder b("world", "chain");
  b.add_body("base", "world", sphere(Vec3::Zero(), 0.1));
  revolute(b, "j1", "world", Isometry::Identity(), Vec3::UnitZ(), {-3, 3});
  b.add_body("upper", "j1_link", sphere(Vec3(0, 0, 0.5), 0.1));
  b.add_joint({"flange_joint", JointKind::Fixed, "j1_link", "flange", at(0, 0, 1)});
  revolute(b, "j2", "flange", Isometry::Identity(), Vec3::UnitY(), {-swing, swing});
  b.add_body("lower", "j2_link", sphere(Vec3(0, 0, 0.5), 0.1));
  b.add_joint({"tool_joint", JointKind::Fixed, "j2_link", "tool", at(0, 0, 1)});
  b.add_body("tool", "tool", sphere(Vec3::Zero(), 0.1));
  return b.build();
}

TEST(CollisionMatrix, AdjacentLinksIncludeFixedJointsAndBridgeLinksWithoutBodies) {
  const CollisionMatrix m = matrix(chain(1.0));
  const auto r = reasons(m);
  EXPECT_EQ(m.link_pairs, 6u);  // world, j1_link, j2_link, tool; the flange has no body
  EXPECT_EQ(r.at({"j1_link", "world"}), "Adjacent");
  EXPECT_EQ(r.at({"j1_link", "j2_link"}), "Adjacent");  // through the flange, which has no body
  EXPECT_EQ(r.at({"j2_link", "tool"}), "Adjacent");     // a fixed joint
  EXPECT_EQ(m.count(CollisionReason::Adjacent), 3u);
  // The rest cannot touch within |j2| <= 1.
  EXPECT_EQ(r.at({"j2_link", "world"}), "Never");
  EXPECT_EQ(r.at({"tool", "world"}), "Never");
  EXPECT_EQ(r.at({"j1_link", "tool"}), "Never");
  EXPECT_EQ(m.enabled(), 0u);
  for (const SrdfDisabledPair& p : m.disabled) EXPECT_LT(p.link1, p.link2);
  EXPECT_TRUE(std::is_sorted(m.disabled.begin(), m.disabled.end(), [](const auto& x, const auto& y) {
    return std::tie(x.link1, x.link2) < std::tie(y.link1, y.link2);
  }));
}

TEST(CollisionMatrix, PairsThatCanTouchStayEnabled) {
  // |j2| up to 3.1: the tool swings down through the base, in about a tenth of the samples.
  const CollisionMatrix m = matrix(chain(3.1));
  const auto r = reasons(m);
  EXPECT_FALSE(r.count({"tool", "world"}));
  EXPECT_EQ(r.at({"j1_link", "tool"}), "Never");  // 0.5 m apart at the closest (j2 = pi)
  EXPECT_EQ(m.enabled(), 1u);
  EXPECT_EQ(m.enabled() + m.disabled.size(), m.link_pairs);
}

TEST(CollisionMatrix, ContactInEverySampleButNotAtTheDefaultIsAlways) {
  // A slider that starts 1e-6 m clear of the base and overlaps it for every q > 1e-6.
  ModelBuilder b("world", "slider");
  b.add_body("base", "world", sphere(Vec3::Zero(), 0.2));
  revolute(b, "hub", "world", Isometry::Identity(), Vec3::UnitZ(), {-3, 3});
  b.add_body("hub", "hub_link", sphere(Vec3(10, 0, 0), 0.1));
  const Interval travel{0, 1};
  b.add_joint({"slide", JointKind::Prismatic, "hub_link", "carriage", Isometry::Identity(), -Vec3::UnitZ(), travel,
               make_operation(OperationSpec{"trans2"}, -Vec3::UnitZ(), travel)});
  b.add_input("slide", InputKind::OneDof, {{"slide"}}, travel);
  b.add_body("carriage", "carriage", sphere(Vec3(0, 0, 0.5 + 1e-6), 0.3));
  const CollisionMatrix m = matrix(b.build());
  const auto r = reasons(m);
  EXPECT_EQ(r.at({"carriage", "world"}), "Always");
  EXPECT_EQ(r.at({"hub_link", "world"}), "Adjacent");
  EXPECT_EQ(r.at({"carriage", "hub_link"}), "Adjacent");
  EXPECT_EQ(m.count(CollisionReason::Always), 1u);
  EXPECT_EQ(m.count(CollisionReason::Default), 0u);
}

// A pendulum hanging from (0, 0, 1) over a base sphere, swinging within `limits`.
Model pendulum(Interval limits) {
  ModelBuilder b("world", "pendulum");
  b.add_body("base", "world", sphere(Vec3::Zero(), 0.3));
  revolute(b, "j1", "world", Isometry::Identity(), Vec3::UnitZ(), {-1, 1});
  b.add_body("axle", "j1_link", sphere(Vec3(0, 0, 1), 0.05));  // a body: j1_link does not bridge world and bob
  revolute(b, "j2", "j1_link", at(0, 0, 1), Vec3::UnitY(), limits);
  b.add_body("bob", "j2_link", sphere(Vec3(0, 0, -1), 0.3));
  // Two rigid companions of the base, not adjacent to it (a mount between): one
  // overlaps the base, one is far away. No joint moves them: decided once.
  b.add_joint({"mount_joint", JointKind::Fixed, "world", "mount", at(0, 5, 0)});
  b.add_body("mount", "mount", sphere(Vec3::Zero(), 0.1));
  b.add_joint({"bracket_joint", JointKind::Fixed, "mount", "bracket", at(0, -5, 0)});
  b.add_body("bracket", "bracket", sphere(Vec3::Zero(), 0.1));
  b.add_joint({"camera_joint", JointKind::Fixed, "mount", "camera", at(0, 1, 0)});
  b.add_body("camera", "camera", sphere(Vec3::Zero(), 0.1));
  return b.build();
}

TEST(CollisionMatrix, DefaultIsTheZeroPostureClampedIntoTheLimits) {
  // j2 = 0 would put the bob into the base; clamped to 0.5 it still overlaps (0.49 m
  // between the centres), clamped to 1.2 it does not (1.13 m) and never can.
  const auto r_touch = reasons(matrix(pendulum({0.5, 3})));
  EXPECT_EQ(r_touch.at({"j2_link", "world"}), "Default");
  const auto r_clear = reasons(matrix(pendulum({1.2, 3})));
  EXPECT_EQ(r_clear.at({"j2_link", "world"}), "Never");

  EXPECT_EQ(r_touch.at({"bracket", "world"}), "Default");  // rigid, overlapping
  EXPECT_EQ(r_touch.at({"camera", "world"}), "Never");     // rigid, 6 m apart
  EXPECT_EQ(r_touch.at({"mount", "world"}), "Adjacent");
}

TEST(CollisionMatrix, SameSeedSameMatrixAndProgressReachesTheEnd) {
  const Model panda = load("panda/panda_primitives.urdf");
  std::vector<int> done;
  CollisionMatrixOptions o;
  o.samples = 200;
  o.seed = 42;
  o.progress = [&](int d, int total) {
    EXPECT_EQ(total, 200);
    done.push_back(d);
  };
  const CollisionMatrix a = compute_collision_matrix(panda, o);
  o.progress = {};
  const CollisionMatrix b = compute_collision_matrix(panda, o);
  ASSERT_EQ(a.disabled.size(), b.disabled.size());
  for (std::size_t i = 0; i < a.disabled.size(); ++i) {
    EXPECT_EQ(a.disabled[i].link1, b.disabled[i].link1);
    EXPECT_EQ(a.disabled[i].link2, b.disabled[i].link2);
    EXPECT_EQ(a.disabled[i].reason, b.disabled[i].reason);
  }
  EXPECT_EQ(a.counts, b.counts);
  ASSERT_FALSE(done.empty());
  EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
  EXPECT_EQ(done.back(), 200);
  EXPECT_GT(a.count(CollisionReason::Never), 0u);
  EXPECT_GT(a.enabled(), 0u);  // the arm can hit itself
  std::size_t total = 0;
  for (std::size_t c : a.counts) total += c;
  EXPECT_EQ(total, a.disabled.size());
}

TEST(CollisionMatrix, WrittenSrdfReadsBackAndDisablesThePairs) {
  TempDir dir("collision_matrix_srdf");
  const std::string urdf = "panda/panda_primitives.urdf";
  const Model bare = load(urdf);
  const CollisionMatrix m = matrix(bare, 200);
  const std::string srdf = (dir.path / "panda.srdf").string();
  write_srdf(srdf, bare.name(), m.disabled);
  const SrdfDisabledCollisions back = read_srdf_disabled_collisions(srdf, bare);
  EXPECT_TRUE(back.warnings.empty());
  ASSERT_EQ(back.pairs.size(), m.disabled.size());
  for (std::size_t i = 0; i < m.disabled.size(); ++i) {
    EXPECT_EQ(back.pairs[i].link1, m.disabled[i].link1);
    EXPECT_EQ(back.pairs[i].link2, m.disabled[i].link2);
    EXPECT_EQ(back.pairs[i].reason, m.disabled[i].reason);
  }
  const Model filtered = load(urdf, srdf);
  EXPECT_LT(filtered.pairs().size(), bare.pairs().size());
  for (const BodyPair& p : filtered.pairs()) {
    std::string a = filtered.frames()[static_cast<std::size_t>(filtered.bodies()[static_cast<std::size_t>(p.a)].frame)].name;
    std::string b = filtered.frames()[static_cast<std::size_t>(filtered.bodies()[static_cast<std::size_t>(p.b)].frame)].name;
    if (b < a) std::swap(a, b);
    EXPECT_FALSE(reasons(m).count({a, b})) << a << " " << b;
  }
}

TEST(CollisionMatrix, InvalidInputNamesIt) {
  const Model model = chain(1.0);
  EXPECT_NE(error_of([&] { matrix(model, 0); }).find("samples"), std::string::npos);

  const std::string unwritable = "/nonexistent_kinsweep_dir/robot.srdf";
  const std::vector<SrdfDisabledPair> one = {{"a", "b", "Never"}};
  EXPECT_NE(error_of([&] { write_srdf(unwritable, "r", one); }).find(unwritable), std::string::npos);
  TempDir dir("collision_matrix_errors");
  const std::vector<SrdfDisabledPair> unnamed = {{"a", "", "Never"}};
  EXPECT_NE(error_of([&] { write_srdf((dir.path / "x.srdf").string(), "r", unnamed); }).find("without link"),
            std::string::npos);

  // An unbounded prismatic input cannot be sampled uniformly.
  ModelBuilder b("world", "rail");
  b.add_body("base", "world", sphere(Vec3::Zero(), 0.1));
  b.add_joint({"rail", JointKind::Prismatic, "world", "cart", Isometry::Identity(), Vec3::UnitX(), std::nullopt,
               make_operation(OperationSpec{"trans2"}, Vec3::UnitX(), Interval{-1, 1})});
  b.add_input("rail", InputKind::OneDof, {{"rail"}});
  b.add_body("cart", "cart", sphere(Vec3::Zero(), 0.1));
  const Model rail = b.build();
  const std::string msg = error_of([&] { matrix(rail); });
  EXPECT_NE(msg.find("input 'rail'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("limits"), std::string::npos) << msg;

  // NaN limits never reach a model: the URDF loader refuses them, naming the joint.
  const std::string nan_urdf = dir.write("nan.urdf", R"(<robot name="r">
  <link name="base"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <link name="arm"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
  <joint name="elbow" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="nan" upper="1" effort="1" velocity="1"/></joint>
</robot>)");
  const std::string nan_msg = error_of([&] { matrix(load_model(nan_urdf)); });
  EXPECT_NE(nan_msg.find("elbow"), std::string::npos) << nan_msg;
}

// Weak agreement with MoveIt's output: the published Panda SRDF disables every pair the
// link graph calls adjacent (and no reason is needed beyond MoveIt's four).
TEST(CollisionMatrix, AdjacentPairsAreDisabledInThePublishedPandaSrdf) {
  const Model panda = load("panda/panda.urdf");
  const CollisionMatrix m = matrix(panda, 1);
  const SrdfDisabledCollisions published = read_srdf_disabled_collisions(data("panda/panda.srdf"));
  std::map<std::pair<std::string, std::string>, std::string> disabled;
  for (const SrdfDisabledPair& p : published.pairs) disabled[std::minmax(p.link1, p.link2)] = p.reason;
  std::size_t adjacent = 0;
  for (const SrdfDisabledPair& p : m.disabled) {
    if (p.reason != "Adjacent") continue;
    ++adjacent;
    ASSERT_TRUE(disabled.count({p.link1, p.link2})) << p.link1 << " " << p.link2;
    EXPECT_EQ(disabled.at({p.link1, p.link2}), "Adjacent") << p.link1 << " " << p.link2;
  }
  EXPECT_EQ(adjacent, 10u);  // link0..link7, the hand through link8 (no body), two fingers
}

State ready_state(const Model& panda) {
  return parse_state(nlohmann::json::parse(R"({"joints": {"panda_joint1": {"position": 0}, "panda_joint2": {"position": -0.785},
      "panda_joint3": {"position": 0}, "panda_joint4": {"position": -2.356}, "panda_joint5": {"position": 0},
      "panda_joint6": {"position": 1.571}, "panda_joint7": {"position": 0.785}}})"),
                     panda);
}

TEST(CollisionMatrix, BareUrdfOverlapWarnsUntilAGeneratedSrdfIsGiven) {
  const std::string urdf = "panda/panda_primitives.urdf";
  const Model bare = load(urdf);
  const State ready = ready_state(bare);
  const std::vector<OverlappingLinks> overlaps = overlapping_checked_links(bare, ready);
  ASSERT_FALSE(overlaps.empty());
  const std::string warning = self_overlap_warning(bare, ready, 2);
  EXPECT_NE(warning.find(overlaps[0].link1 + "/" + overlaps[0].link2), std::string::npos) << warning;
  EXPECT_NE(warning.find(std::to_string(overlaps.size()) + " checked link pair"), std::string::npos) << warning;
  EXPECT_NE(warning.find("kinsweep srdf"), std::string::npos) << warning;

  TempDir dir("collision_matrix_warning");
  const std::string srdf = (dir.path / "panda.srdf").string();
  write_srdf(srdf, bare.name(), matrix(bare, 300).disabled);
  const Model filtered = load(urdf, srdf);
  EXPECT_TRUE(overlapping_checked_links(filtered, ready_state(filtered)).empty());
  EXPECT_EQ(self_overlap_warning(filtered, ready_state(filtered)), "");
  EXPECT_EQ(self_overlap_warning(bare, State{}), "");  // a state frame_poses rejects: no warning
}

}  // namespace
}  // namespace kinsweep
