// Speed scaling: every returned λ is certified (re-checked by a cycle of its own), λ = 1
// when the full cycle is safe, STOP when nothing is, warm start, budgets, bad inputs, no allocation,
// determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/monitor/speed_scaling.hpp"
#include "support/allocation_count.hpp"

namespace kinsweep {
namespace {

Ssch cube_at(const Vec3& c, double h) {
  Ssch s;
  for (int i = 0; i < 8; ++i) s.points.push_back(c + Vec3(i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h));
  return s;
}

// One revolute arm about z with a 10 cm cube at 1 m, and a post of the same size on the
// circle it sweeps, `post_angle` [rad] ahead of q = 0. Braking: 10 ms latency, 2 rad/s².
Model arm_and_post(double post_angle, double velocity_uncertainty = 0.01) {
  ModelBuilder b("world", "arm_and_post");
  const Interval limits{-3, 3};
  b.add_joint({"j1", JointKind::Revolute, "world", "link1", Isometry::Identity(), Vec3::UnitZ(), limits,
               make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), limits)});
  b.add_joint({"to_post", JointKind::Fixed, "world", "post",
               Isometry(Eigen::Translation3d(std::cos(post_angle), std::sin(post_angle), 0.0))});
  JointBraking braking;
  braking.latency = 0.01;
  braking.deceleration = 2.0;
  braking.position_uncertainty = 0.001;
  braking.velocity_uncertainty = velocity_uncertainty;
  b.add_input("j1", InputKind::OneDof, {{"j1"}}, limits, braking);
  b.add_body("arm", "link1", cube_at(Vec3(1, 0, 0), 0.05));
  b.add_body("post", "post", cube_at(Vec3::Zero(), 0.05));
  b.set_safety_distance(0.01);
  return b.build();
}

State moving(const Model& model, double q, double v) {
  State s = State::null(model);
  s.inputs[0].mode = InputState::Mode::PositionVelocity;
  s.inputs[0].position = q;
  s.inputs[0].velocity = v;
  return s;
}

// A model with the workspaces of the cycle and of the query.
struct Scene {
  explicit Scene(double post_angle, double velocity_uncertainty = 0.01)
      : model(arm_and_post(post_angle, velocity_uncertainty)), ws(model), sws(model) {}
  SpeedScalingResult scale(const State& state, const SpeedScalingOptions& options = {}) {
    return speed_scale(model, state, ws, sws, options);
  }
  Model model;
  Workspace ws;
  SpeedScalingWorkspace sws;
};

// The verdict of one cycle on `state` scaled by λ, in a fresh workspace.
Verdict verdict_at(const Model& model, const State& state, double scale) {
  State scaled;
  scale_state(state, scale, scaled);
  Workspace ws(model);
  return run_cycle(model, scaled, ws).verdict;
}

TEST(SpeedScaling, FullCycleSafeGivesOneInOneCycle) {
  Scene scene(1.5);
  const Model& model = scene.model;
  const State state = moving(model, 0.0, 1.0);
  ASSERT_EQ(run_cycle(model, state, scene.ws).verdict, Verdict::Safe);
  const SpeedScalingResult r = scene.scale(state);
  EXPECT_EQ(r.verdict, Verdict::Safe);
  EXPECT_EQ(r.scale, 1.0);
  EXPECT_EQ(r.cycles, 1);
  EXPECT_FALSE(r.out_of_budget);
  EXPECT_EQ(r.workspace_scale, 1.0);
}

TEST(SpeedScaling, ReturnedScaleIsCertifiedAndNearTheEdge) {
  Scene scene(0.2);
  const Model& model = scene.model;
  const State state = moving(model, 0.0, 1.0);
  ASSERT_EQ(run_cycle(model, state, scene.ws).verdict, Verdict::Stop);
  const SpeedScalingOptions options;
  const SpeedScalingResult r = scene.scale(state, options);
  ASSERT_EQ(r.verdict, Verdict::Safe);
  EXPECT_GT(r.scale, 0.0);
  EXPECT_LT(r.scale, 1.0);
  EXPECT_EQ(verdict_at(model, state, r.scale), Verdict::Safe);
  // Here the verdict is monotone: the search ends within the tolerance of the edge.
  EXPECT_EQ(verdict_at(model, state, r.scale + options.tolerance), Verdict::Stop);
  EXPECT_FALSE(r.out_of_budget);
  EXPECT_LE(r.cycles, options.max_cycles);
  EXPECT_EQ(r.cycle.verdict, Verdict::Safe);
}

// Seeded states around the edge: each returned λ is re-checked by a cycle of its own.
// The hit-rate guard keeps the test from passing on states where λ is trivially 0 or 1.
TEST(SpeedScaling, RandomStatesReturnOnlyCertifiedScales) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(0.08, 0.6), q(-0.05, 0.05), v(-0.5, 2.0);
  int partial = 0, stops = 0;
  for (int k = 0; k < 40; ++k) {
    Scene scene(angle(rng));
    const Model& model = scene.model;
    const State state = moving(model, q(rng), v(rng));
    const SpeedScalingResult r = scene.scale(state);
    ASSERT_EQ(r.error, StateError::None);
    if (r.verdict == Verdict::Stop) {
      EXPECT_EQ(r.scale, 0.0);
      EXPECT_EQ(verdict_at(model, state, 0.0), Verdict::Stop);
      ++stops;
      continue;
    }
    EXPECT_EQ(verdict_at(model, state, r.scale), Verdict::Safe) << "k " << k << " scale " << r.scale;
    if (r.scale > 0.0 && r.scale < 1.0) ++partial;
  }
  EXPECT_GE(partial, 8);
  EXPECT_GE(stops, 1);
}

// The search's cycles run verdict-only by default (SpeedScalingOptions::verdict_only): a
// cycle that stops ends at the first pair that settles it. Here the arm's cube passes
// three posts (three pairs), so its stopping cycles end early; every λ is the same as with
// full cycles, and so is every cycle count.
TEST(SpeedScaling, VerdictOnlyCyclesReturnTheSameScale) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0.1, 0.5), q(-0.05, 0.05), v(-0.5, 2.0);
  int partial = 0;
  for (int k = 0; k < 30; ++k) {
    const double first = angle(rng);
    ModelBuilder b("world", "arm_and_posts");
    const Interval limits{-3, 3};
    b.add_joint({"j1", JointKind::Revolute, "world", "link1", Isometry::Identity(), Vec3::UnitZ(), limits,
                 make_operation(OperationSpec{"circ2"}, Vec3::UnitZ(), limits)});
    JointBraking braking;
    braking.latency = 0.01;
    braking.deceleration = 2.0;
    braking.position_uncertainty = 0.001;
    braking.velocity_uncertainty = 0.01;
    b.add_input("j1", InputKind::OneDof, {{"j1"}}, limits, braking);
    b.add_body("arm", "link1", cube_at(Vec3(1, 0, 0), 0.05));
    for (int i = 0; i < 3; ++i) {
      const std::string post = "post" + std::to_string(i);
      const double a = first + 0.15 * i;
      b.add_joint({"to_" + post, JointKind::Fixed, "world", post, Isometry(Eigen::Translation3d(std::cos(a), std::sin(a), 0.0))});
      b.add_body(post, post, cube_at(Vec3::Zero(), 0.05));
    }
    b.set_safety_distance(0.01);
    const Model model = b.build();
    ASSERT_EQ(model.pairs().size(), 3u);
    const State state = moving(model, q(rng), v(rng));
    Workspace ws_only(model), ws_full(model);
    SpeedScalingWorkspace only(model), full(model);
    SpeedScalingOptions o;
    ASSERT_TRUE(o.verdict_only);
    const SpeedScalingResult a = speed_scale(model, state, ws_only, only, o);
    o.verdict_only = false;
    const SpeedScalingResult c = speed_scale(model, state, ws_full, full, o);
    EXPECT_EQ(a.verdict, c.verdict) << "k " << k;
    EXPECT_EQ(a.scale, c.scale) << "k " << k;
    EXPECT_EQ(a.cycles, c.cycles) << "k " << k;
    if (a.verdict == Verdict::Safe) EXPECT_EQ(verdict_at(model, state, a.scale), Verdict::Safe) << "k " << k;
    partial += a.scale > 0.0 && a.scale < 1.0;  // some cycle of the search stopped
  }
  EXPECT_GE(partial, 8);
}

TEST(SpeedScaling, NothingSafeStopsWithScaleZero) {
  Scene scene(0.05);  // the cubes overlap at rest
  const SpeedScalingResult r = scene.scale(moving(scene.model, 0.0, 1.0));
  EXPECT_EQ(r.verdict, Verdict::Stop);
  EXPECT_EQ(r.scale, 0.0);
  EXPECT_EQ(r.error, StateError::None);
  EXPECT_EQ(r.cycles, SpeedScalingOptions{}.max_cycles);  // λ = 1, six halvings, λ = 0
  // On the ramp, λ = 1 is the one full cycle; every λ after it checks the one pair alone.
  EXPECT_EQ(r.full_cycles, 1);
  EXPECT_EQ(r.pair_checks, 8);  // λ = 1 itself after its ramp, six halvings, λ = 0
  EXPECT_EQ(r.workspace_scale, 1.0);
  EXPECT_FALSE(r.out_of_budget);
  EXPECT_EQ(r.cycle.verdict, Verdict::Stop);
  EXPECT_EQ(scene.sws.warm_scale(), 0.0);
  // A full cycle for every λ: the workspace holds the last, λ = 0.
  SpeedScalingOptions full;
  full.ramp = false;
  const SpeedScalingResult f = scene.scale(moving(scene.model, 0.0, 1.0), full);
  EXPECT_EQ(f.verdict, Verdict::Stop);
  EXPECT_EQ(f.full_cycles, f.cycles);
  EXPECT_EQ(f.pair_checks, 0);
  EXPECT_EQ(f.workspace_scale, 0.0);
}

// λ = 0 is not the smallest motion set: with velocity uncertainty and latency the arm may
// drift back into a post behind it, which full speed away from it rules out. The search
// neither assumes nor needs monotonicity.
TEST(SpeedScaling, ZeroCanStopWhereFullSpeedIsSafe) {
  const Model model = arm_and_post(-0.14, 0.5);
  const State state = moving(model, 0.0, 0.6);
  ASSERT_EQ(verdict_at(model, state, 0.0), Verdict::Stop);
  ASSERT_EQ(verdict_at(model, state, 1.0), Verdict::Safe);
  Scene scene(-0.14, 0.5);
  const SpeedScalingResult r = scene.scale(state);
  EXPECT_EQ(r.verdict, Verdict::Safe);
  EXPECT_EQ(r.scale, 1.0);
}

TEST(SpeedScaling, WarmStartTakesFewerCycles) {
  const Model model = arm_and_post(0.3);
  Workspace cold_ws(model), warm_ws(model);
  SpeedScalingWorkspace cold(model), warm(model);
  int cold_cycles = 0, warm_cycles = 0;
  for (int k = 0; k < 20; ++k) {
    const State state = moving(model, 0.002 * k, 1.5);  // creeping towards the post
    cold.reset();
    const SpeedScalingResult c = speed_scale(model, state, cold_ws, cold);
    const SpeedScalingResult w = speed_scale(model, state, warm_ws, warm);
    ASSERT_EQ(c.verdict, Verdict::Safe);
    ASSERT_EQ(w.verdict, Verdict::Safe);
    ASSERT_GT(w.scale, 0.0);
    ASSERT_LT(w.scale, 1.0);
    EXPECT_EQ(verdict_at(model, state, w.scale), Verdict::Safe);
    EXPECT_NEAR(w.scale, c.scale, 2.0 * SpeedScalingOptions{}.tolerance);
    EXPECT_EQ(warm.warm_scale(), w.scale);
    cold_cycles += c.cycles;
    if (k > 0) warm_cycles += w.cycles;
    else cold_cycles -= c.cycles;  // the first warm query is cold too
  }
  EXPECT_LT(warm_cycles, cold_cycles * 3 / 4) << "warm " << warm_cycles << " cold " << cold_cycles;
}

// The edge just crossing λ = 1 (the robot nears the post): after a query that kept full
// speed, λ = 1, 1 - 2·tol and one halving bracket it.
TEST(SpeedScaling, WarmStartFromFullSpeed) {
  Scene scene(0.2);
  const double edge = scene.scale(moving(scene.model, 0.0, 1.0)).scale;  // of velocity 1
  scene.sws.reset();
  ASSERT_EQ(scene.scale(moving(scene.model, 0.0, 0.99 * edge)).scale, 1.0);
  ASSERT_EQ(scene.sws.warm_scale(), 1.0);
  const State state = moving(scene.model, 0.0, 1.01 * edge);
  const SpeedScalingResult r = scene.scale(state);
  EXPECT_EQ(r.verdict, Verdict::Safe);
  EXPECT_EQ(verdict_at(scene.model, state, r.scale), Verdict::Safe);
  EXPECT_GT(r.scale, 0.95);
  EXPECT_LE(r.cycles, 3);
  EXPECT_FALSE(r.out_of_budget);
}

TEST(SpeedScaling, CycleAndTimeBudgetsHold) {
  const Model model = arm_and_post(0.2);
  Workspace ws(model);
  const State state = moving(model, 0.0, 1.0);
  for (int max_cycles = -1; max_cycles <= 8; ++max_cycles) {
    SpeedScalingWorkspace sws(model);
    SpeedScalingOptions o;
    o.max_cycles = max_cycles;
    o.tolerance = 0.0;  // halve until the budget ends it
    const SpeedScalingResult r = speed_scale(model, state, ws, sws, o);
    EXPECT_EQ(r.cycles, std::max(1, max_cycles));
    EXPECT_TRUE(r.out_of_budget);
    if (r.verdict == Verdict::Safe) EXPECT_EQ(verdict_at(model, state, r.scale), Verdict::Safe);
    if (max_cycles <= 1) EXPECT_EQ(r.verdict, Verdict::Stop);  // only λ = 1 was evaluated
  }
  // A scripted clock advancing 10 µs per read, so every cycle seems to take 10 µs: a 35 µs
  // budget allows the first cycle and two more (read at 10 and 20 µs after the start, a
  // cycle then ending by 30 µs), not a fourth (read at 30 µs, it would end at 40 µs).
  // With the ramp, λ = 1's own pair check after its ramp takes the second slot.
  static double t = 0.0;
  SpeedScalingOptions o;
  o.max_cycles = 100;
  o.tolerance = 0.0;
  o.budget_us = 35.0;
  o.clock_us = [] { return t += 10.0; };
  o.ramp = false;
  SpeedScalingWorkspace sws(model);
  const SpeedScalingResult r = speed_scale(model, state, ws, sws, o);
  EXPECT_EQ(r.cycles, 3);
  EXPECT_TRUE(r.out_of_budget);
  o.ramp = true;
  t = 0.0;
  SpeedScalingWorkspace sws_ramp(model);
  const SpeedScalingResult ramp = speed_scale(model, state, ws, sws_ramp, o);
  EXPECT_EQ(ramp.cycles, 2);
  EXPECT_EQ(ramp.pair_checks, 2);
  EXPECT_TRUE(ramp.out_of_budget);
  // A NaN budget is no budget, as 0 is: max_cycles alone ends the search.
  o.budget_us = std::numeric_limits<double>::quiet_NaN();
  o.max_cycles = 6;
  SpeedScalingWorkspace sws_nan(model);
  EXPECT_EQ(speed_scale(model, state, ws, sws_nan, o).cycles, 6);
}

TEST(SpeedScaling, BadInputsStopNamingTheInput) {
  Scene scene(1.5);
  const Model& model = scene.model;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto& [q, v] : {std::pair{0.0, nan}, std::pair{nan, 1.0}, std::pair{0.0, inf}}) {
    const SpeedScalingResult r = scene.scale(moving(model, q, v));
    EXPECT_EQ(r.verdict, Verdict::Stop);
    EXPECT_EQ(r.scale, 0.0);
    EXPECT_EQ(r.error, StateError::NonFinite);
    EXPECT_EQ(r.error_input, 0);
    EXPECT_EQ(r.cycles, 1);
    EXPECT_NE(describe_error(model, r.cycle).find("'j1'"), std::string::npos) << describe_error(model, r.cycle);
  }
  const SpeedScalingResult wrong = scene.scale(State{});
  EXPECT_EQ(wrong.verdict, Verdict::Stop);
  EXPECT_EQ(wrong.error, StateError::WrongSize);
}

TEST(SpeedScaling, ScalesJointAndVehicleVelocitiesOnly) {
  State s;
  s.inputs.resize(3);
  s.inputs[0].mode = InputState::Mode::PositionVelocity;
  s.inputs[0].position = 0.4;
  s.inputs[0].velocity = 2.0;
  s.inputs[1].mode = InputState::Mode::Interval;
  s.inputs[1].interval = {0.1, 0.3};
  s.inputs[2].mode = InputState::Mode::Pose;
  s.inputs[2].from_velocity = true;
  s.inputs[2].xyz = Vec3(1, 2, 0);
  s.inputs[2].linear_velocity = 1.0;
  s.inputs[2].angular_velocity = -0.5;
  State out;
  scale_state(s, 0.25, out);
  EXPECT_EQ(out.inputs[0].position, 0.4);
  EXPECT_EQ(out.inputs[0].velocity, 0.5);
  EXPECT_EQ(out.inputs[1].interval.lo, 0.1);
  EXPECT_EQ(out.inputs[1].interval.hi, 0.3);
  EXPECT_EQ(out.inputs[2].xyz, Vec3(1, 2, 0));
  EXPECT_EQ(out.inputs[2].linear_velocity, 0.25);
  EXPECT_EQ(out.inputs[2].angular_velocity, -0.125);
}

TEST(SpeedScaling, AllocatesNothing) {
  Scene scene(0.2);
  const Model& model = scene.model;
  const State partial = moving(model, 0.0, 1.0), safe = moving(model, 0.0, -1.0), bad = moving(model, 0.0, std::nan(""));
  Scene overlap_scene(0.05);
  const State overlap = moving(overlap_scene.model, 0.0, 1.0);
  scene.scale(partial);  // warm-up
  overlap_scene.scale(overlap);
  SpeedScalingOptions budgeted;
  budgeted.budget_us = 1e6;
  const long before = testing::allocations.load();
  for (int i = 0; i < 50; ++i) {
    scene.scale(partial);
    scene.scale(safe, budgeted);
    scene.scale(bad);
    overlap_scene.scale(overlap);
  }
  EXPECT_EQ(testing::allocations.load() - before, 0);
}

TEST(SpeedScaling, DeterministicBitIdentical) {
  const Model model = arm_and_post(0.25);
  Workspace ws_a(model), ws_b(model);
  SpeedScalingWorkspace a(model), b(model);
  for (int k = 0; k < 15; ++k) {
    const State state = moving(model, 0.003 * k, 1.0 + 0.05 * k);
    const SpeedScalingResult ra = speed_scale(model, state, ws_a, a), rb = speed_scale(model, state, ws_b, b);
    EXPECT_EQ(std::memcmp(&ra.scale, &rb.scale, sizeof(double)), 0);
    EXPECT_EQ(ra.cycles, rb.cycles);
    EXPECT_EQ(ra.verdict, rb.verdict);
    EXPECT_EQ(std::memcmp(&ra.cycle.min_distance, &rb.cycle.min_distance, sizeof(double)), 0);
  }
}

}  // namespace
}  // namespace kinsweep
