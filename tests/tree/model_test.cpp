// Tree structure: frames, lowest common frames, pair filtering, workspace sizing.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "support/models.hpp"
#include "support/operations.hpp"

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

// Every braking parameter the cycle reads is checked when the input is added, so a built
// Model's cycle needs no error path for them (latency_acceleration included).
TEST(Model, InvalidBrakingIsRefusedNamingTheInputAndParameter) {
  const double nan = std::nan("");
  const std::vector<std::pair<const char*, JointBraking>> bad = {
      {"latency", JointBraking{.latency = -0.1}},
      {"deceleration", JointBraking{.deceleration = 0.0}},
      {"safety_factor", JointBraking{.safety_factor = 0.5}},
      {"position_uncertainty", JointBraking{.position_uncertainty = nan}},
      {"velocity_uncertainty", JointBraking{.velocity_uncertainty = -1.0}},
      {"latency_acceleration", JointBraking{.latency_acceleration = nan}},
      {"latency_acceleration", JointBraking{.latency_acceleration = -2.0}},
  };
  for (const auto& [parameter, braking] : bad) {
    ModelBuilder b("world");
    ModelBuilder::JointSpec j{"j", JointKind::Revolute, "world", "c", Isometry::Identity(), Vec3::UnitZ(), std::nullopt,
                              make_operation(OperationSpec{"circ1"}, Vec3::UnitZ(), std::nullopt)};
    b.add_joint(j);
    try {
      b.add_input("j", InputKind::OneDof, {{"j"}}, std::nullopt, braking);
      ADD_FAILURE() << parameter << ": accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("input 'j'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(parameter), std::string::npos) << e.what();
    }
  }
  // The vehicle's parameters, checked on every input as well.
  const std::vector<std::pair<const char*, VehicleBraking>> bad_vehicle = {
      {"latency_linear_acceleration", VehicleBraking{.latency_linear_acceleration = -1.0}},
      {"latency_angular_acceleration", VehicleBraking{.latency_angular_acceleration = nan}},
      {"slip_speed", VehicleBraking{.slip_speed = -0.1}},
  };
  for (const auto& [parameter, braking] : bad_vehicle) {
    ModelBuilder b("world");
    b.add_joint({"j", JointKind::Revolute, "world", "c", Isometry::Identity(), Vec3::UnitZ(), std::nullopt,
                 make_operation(OperationSpec{"circ1"}, Vec3::UnitZ(), std::nullopt)});
    try {
      b.add_input("j", InputKind::OneDof, {{"j"}}, std::nullopt, JointBraking{}, braking);
      ADD_FAILURE() << parameter << ": accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(parameter), std::string::npos) << e.what();
    }
  }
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

namespace kind_match {


std::vector<JointOperationPtr> every_operation() {
  std::vector<JointOperationPtr> ops;
  for (const std::string& type : operation_types())
    if (type != "fixed") ops.push_back(make_operation(OperationSpec{type}, Vec3::UnitZ()));
  // A user operation that reads the coordinate q of a joint whose kinematics the tree
  // does not know (a screw, a cam).
  ops.push_back(std::make_shared<testing::StillOperation>(JointKind::Custom, 1.0, "custom_lift"));
  return ops;
}

constexpr JointKind moving_kinds[] = {JointKind::Revolute, JointKind::Prismatic, JointKind::Location,
                                      JointKind::Orientation, JointKind::Vehicle, JointKind::Custom};

}  // namespace kind_match

// Circ2 on a location joint would read q = [0, 0] and return the point unmoved: not
// conservative. Every (joint kind, operation) pair is tried, when the joint is added and
// when its operation is replaced; only matching kinds are accepted, and the refusal
// names the joint, the operation and both kinds.
TEST(Model, OperationOfAnotherJointKindIsRefused) {
  using namespace kind_match;
  const auto ops = every_operation();
  std::set<JointKind> op_kinds;
  int accepted = 0, refused = 0;
  for (const JointKind kind : moving_kinds) {
    for (const JointOperationPtr& op : ops) {
      op_kinds.insert(op->motion_kind());
      const bool match = op->motion_kind() == kind;
      const auto add = [&](ModelBuilder& b, const JointOperationPtr& with) {
        ModelBuilder::JointSpec s;
        s.name = "j";
        s.kind = kind;
        s.parent = "world";
        s.child = "link";
        s.op = with;
        b.add_joint(s);
      };
      ModelBuilder direct("world");
      if (match) {
        EXPECT_NO_THROW(add(direct, op)) << op->name() << " on " << to_string(kind);
        ++accepted;
        continue;
      }
      ++refused;
      try {
        add(direct, op);
        ADD_FAILURE() << op->name() << " accepted on a " << to_string(kind) << " joint";
      } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("joint 'j'"), std::string::npos) << what;
        EXPECT_NE(what.find(op->name()), std::string::npos) << what;
        EXPECT_NE(what.find(to_string(kind)), std::string::npos) << what;
        EXPECT_NE(what.find(to_string(op->motion_kind())), std::string::npos) << what;
      }
      // The same refusal when a matching joint's operation is replaced afterwards.
      ModelBuilder replaced("world");
      const auto matching = std::find_if(ops.begin(), ops.end(), [&](const auto& o) { return o->motion_kind() == kind; });
      ASSERT_NE(matching, ops.end()) << "no operation of kind " << to_string(kind);
      add(replaced, *matching);
      EXPECT_THROW(replaced.set_operation("j", op), Error) << op->name() << " replaced onto " << to_string(kind);
      EXPECT_NO_THROW(replaced.set_operation("j", *matching));
    }
  }
  // Every moving kind has an operation, so both branches ran for each kind.
  EXPECT_EQ(op_kinds.size(), std::size(moving_kinds));
  EXPECT_EQ(accepted, static_cast<int>(ops.size()));
  EXPECT_EQ(refused, static_cast<int>(ops.size()) * (static_cast<int>(std::size(moving_kinds)) - 1));
}

}  // namespace
}  // namespace kinsweep

namespace kinsweep {
namespace {

// A gripper welded to a flange (fixed joint), a second body on the same link, and a
// table fixed in the world: pairs with no moving joint between them are left out, listed
// in rigid_pairs(), and kept when the user allows them.
ModelBuilder welded(PairFilter filter = {}) {
  ModelBuilder b("world");
  ModelBuilder::JointSpec arm{"j1", JointKind::Revolute, "world", "arm"};
  arm.op = make_operation(OperationSpec{"circ1"}, Vec3::UnitZ());
  b.add_joint(arm);
  b.add_joint({"weld", JointKind::Fixed, "arm", "flange"});
  b.add_joint({"tool", JointKind::Fixed, "flange", "gripper"});
  b.add_joint({"room", JointKind::Fixed, "world", "table_frame"});
  b.add_joint({"room2", JointKind::Fixed, "world", "wall_frame"});
  b.add_input("j1", InputKind::OneDof, {{"j1"}});
  b.add_body("arm", "arm", cube(0.1));
  b.add_body("gripper", "gripper", cube(0.1));
  b.add_body("table", "table_frame", cube(0.5));
  b.add_body("wall", "wall_frame", cube(0.5));
  b.set_pair_filter(std::move(filter));
  return b;
}

TEST(Model, PairsWithNoMovingJointBetweenThemAreLeftOut) {
  const Model m = welded().build();
  const auto names = pair_names(m);
  EXPECT_FALSE(names.count({"arm", "gripper"}));  // through two fixed joints
  EXPECT_FALSE(names.count({"table", "wall"}));   // both fixed in the world
  EXPECT_TRUE(names.count({"arm", "table"}));
  EXPECT_TRUE(names.count({"gripper", "wall"}));
  std::set<std::pair<std::string, std::string>> rigid;
  for (const BodyPair& p : m.rigid_pairs()) rigid.insert({m.bodies()[p.a].name, m.bodies()[p.b].name});
  EXPECT_EQ(rigid, (std::set<std::pair<std::string, std::string>>{{"arm", "gripper"}, {"table", "wall"}}));

  PairFilter keep;
  keep.skip_rigid = false;
  EXPECT_TRUE(pair_names(welded(keep).build()).count({"arm", "gripper"}));
  PairFilter allow;
  allow.allowed = {{"table", "wall"}};
  EXPECT_TRUE(pair_names(welded(allow).build()).count({"table", "wall"}));
}

}  // namespace
}  // namespace kinsweep
