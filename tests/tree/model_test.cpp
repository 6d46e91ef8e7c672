// Tree structure: frames, lowest common frames, pair filtering, workspace sizing.
#include <gtest/gtest.h>

#include <set>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/operation_factory.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/tree/workspace.hpp"
#include "support/models.hpp"

namespace kinsweep {
namespace {

using testing::cube;

ModelBuilder arm(PairFilter filter = {}) { return testing::small_arm(std::move(filter)); }

std::set<std::pair<std::string, std::string>> pair_names(const Model& m) {
  std::set<std::pair<std::string, std::string>> out;
  for (const BodyPair& p : m.pairs()) out.insert({m.bodies()[p.a].name, m.bodies()[p.b].name});
  return out;
}

TEST(Model, FramesAndCommonFrame) {
  const Model m = arm().build();
  EXPECT_EQ(m.frames().size(), 5u);
  EXPECT_EQ(m.common_frame(m.find_frame("link3"), m.find_frame("table")), m.find_frame("world"));
  EXPECT_EQ(m.common_frame(m.find_frame("link3"), m.find_frame("link1")), m.find_frame("link1"));
  const auto path = m.body_path(m.find_body("link3"));
  ASSERT_EQ(path.size(), 4u);
  EXPECT_EQ(m.frames()[path.back()].name, "world");
}

TEST(Model, AdjacentAndSameLinkPairsAreSkipped) {
  const Model m = arm().build();
  const auto names = pair_names(m);
  EXPECT_FALSE(names.count({"link1", "link2"}));
  EXPECT_FALSE(names.count({"link2", "link3"}));
  EXPECT_TRUE(names.count({"link1", "link3"}));
  EXPECT_TRUE(names.count({"link1", "table"}));
  for (const BodyPair& p : m.pairs())
    if (m.bodies()[p.a].name == "link1" && m.bodies()[p.b].name == "link3") EXPECT_EQ(m.frames()[p.frame].name, "link1");
}

TEST(Model, DisabledAndAllowedPairs) {
  PairFilter f;
  f.disabled = {{"link3", "table"}, {"link1", "link3"}};
  f.allowed = {{"link1", "link2"}, {"link1", "link3"}};  // allow wins over disable and adjacency
  const auto names = pair_names(arm(f).build());
  EXPECT_FALSE(names.count({"link3", "table"}));
  EXPECT_TRUE(names.count({"link1", "link2"}));
  EXPECT_TRUE(names.count({"link1", "link3"}));
}

TEST(Model, MimicJointsFollowTheirMaster) {
  const Model m = arm().build();
  const Joint& j3 = m.joints()[m.find_joint("j3")];
  EXPECT_EQ(m.inputs()[j3.input].name, "j2");
  EXPECT_DOUBLE_EQ(j3.multiplier, -2.0);
  EXPECT_DOUBLE_EQ(j3.offset, 0.5);
}

TEST(Model, BadSpecificationsNameTheInput) {
  ModelBuilder b("world");
  ModelBuilder::JointSpec j{"j", JointKind::Revolute, "nowhere", "c"};
  j.op = make_operation(OperationSpec{"circ1"}, Vec3::UnitZ(), std::nullopt);
  try {
    b.add_joint(j);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos);
  }
  EXPECT_THROW(b.add_body("x", "missing_frame", cube(1)), Error);
  Ssch nan = cube(1);
  nan.points[3].x() = std::nan("");
  EXPECT_THROW(b.add_body("x", "world", nan), Error);
  ModelBuilder::JointSpec moving{"m", JointKind::Revolute, "world", "c"};  // no operation
  EXPECT_THROW(b.add_joint(moving), Error);
  ModelBuilder::JointSpec orphan{"o", JointKind::Revolute, "world", "c2", Isometry::Identity(), Vec3::UnitZ(), std::nullopt,
                                 make_operation(OperationSpec{"circ1"}, Vec3::UnitZ(), std::nullopt)};
  b.add_joint(orphan);
  EXPECT_THROW(b.build(), Error);  // no input drives joint 'o'
}

TEST(Workspace, PointExplosionIsRefusedUpFront) {
  ModelBuilder b("world");
  std::string parent = "world";
  for (int i = 0; i < 40; ++i) {
    const std::string child = "l" + std::to_string(i);
    ModelBuilder::JointSpec j{"j" + std::to_string(i), JointKind::Revolute, parent, child, Isometry::Identity(),
                              Vec3::UnitZ(), Interval{-1, 1}, make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), Interval{-1, 1})};
    b.add_joint(j);
    b.add_input(j.name, InputKind::OneDof, {{j.name}});
    parent = child;
  }
  b.add_body("tip", parent, cube(0.1));
  const Model m = b.build();
  WorkspaceOptions uncapped;
  uncapped.max_points_per_volume = 0;
  uncapped.volumes = VolumeSet::Every;  // no pairs: only every-frame volumes would explode
  try {
    Workspace ws(m, uncapped);
    FAIL() << "expected refusal";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tip"), std::string::npos);
  }
  // With the default cap the same chain is bounded: at most cap x 2 points per level.
  Workspace capped(m);
  EXPECT_LE(capped.point_capacity(), 41u * 2u * WorkspaceOptions{}.max_points_per_volume + 8u);
}

}  // namespace
}  // namespace kinsweep
