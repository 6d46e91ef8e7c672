// Large and deep models (docs/limits.md): 1,000 bodies and a 100-joint chain work with
// bounded points, memory and time; without a point cap the chain is refused up front
// with a message naming the body, never an explosion of points.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "kinsweep/core/error.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "support/models.hpp"

namespace kinsweep {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// `arms` chains of `links` revolute joints (Circ2, limits ±2 rad) standing on a grid
// 1 m apart, one 8-point cube per link: arms·links bodies.
Model forest(int arms, int links) {
  ModelBuilder b("world", "forest");
  const Interval limits{-2, 2};
  const auto op_z = make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), limits);
  const auto op_y = make_operation(OperationSpec{"circ2"}, Vec3::UnitY(), limits);
  const int side = static_cast<int>(std::ceil(std::sqrt(arms)));
  for (int a = 0; a < arms; ++a) {
    std::string parent = "world";
    for (int l = 0; l < links; ++l) {
      const std::string name = "a" + std::to_string(a) + "_" + std::to_string(l);
      const Isometry X(Eigen::Translation3d(l == 0 ? Vec3(a % side, a / side, 0) : Vec3(0, 0, 0.1)));
      const bool z = l % 2 == 0;
      b.add_joint({name, JointKind::Revolute, parent, name, X, z ? Vec3::UnitZ() : Vec3::UnitY(), limits,
                   z ? op_z : op_y});
      b.add_input(name, InputKind::OneDof, {{name}}, limits);
      b.add_body(name, name, testing::cube(0.03));
      parent = name;
    }
  }
  return b.build();
}

// Every 1-DOF input moving over [0, 0.05].
State moving(const Model& model) {
  State s = State::null(model);
  for (InputState& x : s.inputs) {
    x.mode = InputState::Mode::Interval;
    x.interval = {0.0, 0.05};
  }
  return s;
}

struct Figures {
  double build_ms, workspace_ms, cycle_ms;
  std::size_t points, pairs, bytes;
};

Figures measure(const Model& model, const WorkspaceOptions& options, CycleResult* result) {
  const auto t0 = Clock::now();
  Workspace ws(model, options);
  const double workspace_ms = ms_since(t0);
  const State s = moving(model);
  CycleResult r = run_cycle(model, s, ws);
  const auto t1 = Clock::now();
  r = run_cycle(model, s, ws);
  const double cycle_ms = ms_since(t1);
  *result = r;
  // Points, and per pair its result, two levels, its place in the order and its bound.
  const std::size_t bytes =
      ws.point_capacity() * sizeof(Vec3) + ws.pairs().size() * (sizeof(PairResult) + 3 * sizeof(int) + sizeof(double));
  return {0.0, workspace_ms, cycle_ms, ws.point_capacity(), ws.pairs().size(), bytes};
}

// Points a workspace may hold at most: every level of every body at the cap.
// The workspace holds, per volume, room for the operation's output before reduction:
// at most cap (or the body's own points) times the widest operation.
std::size_t point_bound(const Model& model, std::size_t cap) {
  std::size_t widest = 1;
  for (const Joint& j : model.joints())
    if (j.op) widest = std::max(widest, static_cast<std::size_t>(j.op->max_points()));
  std::size_t bound = 0;
  for (const BodyIndex b : indices<BodyIndex>(model.bodies().size()))
    bound += model.body_path(b).size() * std::max(cap, model.bodies()[b].shape.points.size()) * widest;
  return bound;
}

TEST(Limits, ThousandBodies) {
  const auto t0 = Clock::now();
  const Model model = forest(100, 10);
  const double build_ms = ms_since(t0);
  ASSERT_EQ(model.bodies().size(), 1000u);
  CycleResult r;
  Figures f = measure(model, WorkspaceOptions{}, &r);
  f.build_ms = build_ms;
  std::printf("1,000 bodies (100 arms x 10 joints): %zu pairs, %zu points (%.1f MB workspace); build %.0f ms, "
              "workspace %.0f ms, cycle %.1f ms\n",
              f.pairs, f.points, f.bytes / 1e6, f.build_ms, f.workspace_ms, f.cycle_ms);
  EXPECT_EQ(r.error, StateError::None);
  EXPECT_EQ(r.verdict, Verdict::Safe);  // arms 1 m apart, moving 0.05 rad
  EXPECT_LE(f.points, point_bound(model, 64));
  EXPECT_LT(f.bytes, 200'000'000u);  // docs/limits.md
}

TEST(Limits, HundredJointChain) {
  const auto t0 = Clock::now();
  const Model model = forest(1, 100);
  const double build_ms = ms_since(t0);
  for (const std::size_t cap : {16, 64}) {
    WorkspaceOptions o;
    o.max_points_per_volume = cap;
    CycleResult r;
    Figures f = measure(model, o, &r);
    f.build_ms = build_ms;
    std::printf("100-joint chain, cap %zu: %zu pairs, %zu points (%.1f MB workspace); build %.0f ms, "
                "workspace %.0f ms, cycle %.2f ms; min distance %.4f m\n",
                cap, f.pairs, f.points, f.bytes / 1e6, f.build_ms, f.workspace_ms, f.cycle_ms, r.min_distance);
    EXPECT_EQ(r.error, StateError::None);
    EXPECT_LE(f.points, point_bound(model, cap));
    EXPECT_FALSE(std::isnan(r.min_distance));
  }
}

TEST(Limits, UncappedChainIsRefusedUpFront) {
  const Model model = forest(1, 100);
  WorkspaceOptions o;
  o.max_points_per_volume = 0;  // no cap: Circ2 triples the points at every joint
  std::string message;
  const auto t0 = Clock::now();
  try {
    Workspace ws(model, o);
    ADD_FAILURE() << "an uncapped 100-joint chain was accepted with " << ws.point_capacity() << " points";
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_LT(ms_since(t0), 1000.0) << "refused only after allocating";
  EXPECT_NE(message.find("body '"), std::string::npos) << message;
  EXPECT_NE(message.find("20000000"), std::string::npos) << message;
  std::printf("uncapped chain: %s\n", message.c_str());
}

// One volume alone would pass the budget: refused naming the body and the frame.
TEST(Limits, OneVolumeBeyondTheBudgetIsRefusedNamingItsFrame) {
  ModelBuilder b("world", "one");
  const Interval limits{-2, 2};
  b.add_joint({"j", JointKind::Revolute, "world", "link", Isometry::Identity(), Vec3::UnitZ(), limits,
               make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), limits)});
  b.add_input("j", InputKind::OneDof, {{"j"}}, limits);
  Ssch big;
  for (int i = 0; i < 600; ++i) big.points.emplace_back(0.1 + 0.001 * i, 0.0, 0.0);
  b.add_body("big", "link", big);
  const Model model = b.build();
  WorkspaceOptions o;
  o.volumes = VolumeSet::Every;  // no pairs: the root volume is asked for directly
  o.max_points_per_volume = 0;
  o.max_total_points = 1000;  // 600 points fit; their Circ2 sweep (1,200) does not
  std::string message;
  try {
    Workspace ws(model, o);
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("body 'big': its swept volume in frame 'world' could need more than 1000"), std::string::npos)
      << message;
}

TEST(Limits, TotalPointBudgetRefusesLargeModels) {
  const Model model = forest(100, 10);
  WorkspaceOptions o;
  o.max_total_points = 100'000;
  std::string message;
  try {
    Workspace ws(model, o);
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("100000"), std::string::npos) << message;
}

}  // namespace
}  // namespace kinsweep
