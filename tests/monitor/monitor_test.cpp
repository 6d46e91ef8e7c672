// The monitor cycle: fail-safe verdicts on hostile states, determinism, zero allocation.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <vector>

#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "support/allocation_counter.hpp"
#include "support/models.hpp"
#include "support/random_tree.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"


namespace kinsweep {
namespace {

struct Fixture : ::testing::Test {
  Model model = testing::small_arm().build();
  Workspace ws{model};
  State state = State::null(model);
  void set(int input, double lo, double hi) {
    state.inputs[input].mode = InputState::Mode::Interval;
    state.inputs[input].interval = {lo, hi};
  }
};

TEST_F(Fixture, NullStateIsSafeAndFar) {
  const CycleResult r = run_cycle(model, state, ws);
  EXPECT_EQ(r.error, StateError::None);
  EXPECT_EQ(r.verdict, Verdict::Safe);
  EXPECT_GT(r.min_distance, 0.5);
}

TEST_F(Fixture, HostileStatesStop) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  struct Case {
    double lo, hi;
    StateError error;
  } cases[] = {{nan, 0, StateError::NonFinite}, {0, inf, StateError::NonFinite}, {-inf, 0, StateError::NonFinite},
               {0.5, 0.1, StateError::InvertedInterval}};
  for (const Case& c : cases) {
    State s = State::null(model);
    s.inputs[1].mode = InputState::Mode::Interval;
    s.inputs[1].interval = {c.lo, c.hi};
    const CycleResult r = run_cycle(model, s, ws);
    EXPECT_EQ(r.verdict, Verdict::Stop);
    EXPECT_EQ(r.error, c.error);
    EXPECT_EQ(r.error_input, 1);
    EXPECT_NE(describe_error(model, r).find("'j2'"), std::string::npos) << describe_error(model, r);
  }
  State s = State::null(model);
  s.inputs[0].mode = InputState::Mode::PositionVelocity;
  s.inputs[0].velocity = nan;
  EXPECT_EQ(run_cycle(model, s, ws).verdict, Verdict::Stop);
  State wrong;
  EXPECT_EQ(run_cycle(model, wrong, ws).error, StateError::WrongSize);
  EXPECT_EQ(run_cycle(model, wrong, ws).verdict, Verdict::Stop);
}

// Intervals of many turns: the result is finite and, against sampled configurations of
// the motion (exact static distances), never above the truth.
TEST_F(Fixture, HugeIntervalsStayConservativeAndFinite) {
  set(0, -1e3, 1e3);  // far more than a full turn
  set(1, -2, 2);
  const CycleResult r = run_cycle(model, state, ws);
  EXPECT_EQ(r.error, StateError::None);
  EXPECT_TRUE(std::isfinite(r.min_distance));
  testing::Rng rng(62);
  const auto pairs = model.pairs();
  std::vector<Isometry> config(model.joints().size(), Isometry::Identity());
  std::vector<double> truth(pairs.size(), std::numeric_limits<double>::infinity());
  for (int k = 0; k < testing::scaled(300, 30); ++k) {
    for (std::size_t j = 0; j < config.size(); ++j) config[j] = testing::sample_joint(rng, model.joints()[j], ws.motions()[j]);
    for (const PairIndex p : indices<PairIndex>(pairs.size())) {
      const Ssch a = testing::placed(model, pairs[p].a, config), b = testing::placed(model, pairs[p].b, config);
      truth[p] = std::min(truth[p], std::max(0.0, reference_hull_distance(a.points, b.points).distance - a.radius - b.radius));
    }
  }
  int apart = 0;  // not vacuous: some pair keeps a distance through the turns
  for (const PairIndex p : indices<PairIndex>(pairs.size())) {
    EXPECT_LE(ws.pairs()[p].distance.distance, truth[p] + 1e-9) << "pair " << p;
    EXPECT_LE(ws.pairs()[p].distance.lower_bound, truth[p] + 1e-9) << "pair " << p;
    apart += ws.pairs()[p].distance.distance > 0.0;
  }
  EXPECT_GT(apart, 0);
}

TEST_F(Fixture, StopWhenVolumesReachEachOther) {
  // The table is 1.8 m from link1's cube: a larger safety distance must stop.
  ModelBuilder b = testing::small_arm();
  b.set_safety_distance(1.9);
  const Model near = b.build();
  Workspace w(near);
  EXPECT_EQ(run_cycle(near, State::null(near), w).verdict, Verdict::Stop);
}

TEST_F(Fixture, DeterministicBitIdentical) {
  set(0, 0.1, 0.4);
  set(1, -0.3, 0.2);
  run_cycle(model, state, ws);
  std::vector<double> first;
  for (const PairResult& p : ws.pairs()) first.push_back(p.distance.distance);
  Workspace other(model);
  run_cycle(model, state, other);
  for (std::size_t i = 0; i < first.size(); ++i)
    EXPECT_EQ(std::memcmp(&first[i], &other.pairs()[i].distance.distance, sizeof(double)), 0);
}

TEST_F(Fixture, CycleAllocatesNothing) {
  set(0, 0.1, 0.4);
  state.inputs[1].mode = InputState::Mode::PositionVelocity;
  state.inputs[1].position = 0.2;
  state.inputs[1].velocity = 0.5;
  run_cycle(model, state, ws);  // warm-up
  State bad = state;
  bad.inputs[0].interval.lo = std::nan("");
  const long before = testing::allocations.load();
  for (int i = 0; i < 100; ++i) run_cycle(model, state, ws);
  run_cycle(model, bad, ws);  // the error path allocates nothing either
  EXPECT_EQ(testing::allocations.load() - before, 0);
}

// The lifted-pieces check (WorkspaceOptions::lift_piece_extent) in the cycle: random
// mobile bases whose stopping lifted pairs the pieces raise; those cycles allocate
// nothing and give bit-identical results in a second workspace.
TEST(LiftedPieces, CycleAllocatesNothingAndIsDeterministic) {
  testing::Rng rng(20261222);
  CycleOptions options;
  options.recheck_every_lifted_pair = true;
  int used = 0;
  // How many random trees the pieces decide depends on the compiler's rounding: look
  // through enough of them to find several.
  for (int trial = 0; trial < 1000 && used < 4; ++trial) {
    testing::RandomTree t = testing::make_tree(rng, 1 + trial % 4, true);
    const WorkspaceOptions wo{.lift_piece_extent = 0.1};
    Workspace ws(t.model, wo), other(t.model, wo);
    run_cycle(t.model, t.state, ws, options);  // warm-up
    bool pieces = false;
    for (const PairResult& p : ws.pairs()) pieces = pieces || p.lifted_pieces > 0;
    if (!pieces) continue;
    ++used;
    const long before = testing::allocations.load();
    for (int i = 0; i < 20; ++i) run_cycle(t.model, t.state, ws, options);
    EXPECT_EQ(testing::allocations.load() - before, 0) << "trial " << trial;
    for (int i = 0; i < 21; ++i) run_cycle(t.model, t.state, other, options);  // the same warm starts
    for (const PairIndex p : indices<PairIndex>(ws.pairs().size())) {
      EXPECT_EQ(std::memcmp(&ws.pairs()[p].distance.lower_bound, &other.pairs()[p].distance.lower_bound, sizeof(double)), 0);
      EXPECT_EQ(ws.pairs()[p].lifted_pieces, other.pairs()[p].lifted_pieces);
      if (ws.pairs()[p].lifted_pieces == 0) continue;
      // The reported bound is the least piece distance, above both other bounds.
      const PairIndex pi = p;
      const bool lifted_a = ws.pair_lifted_body(pi) == t.model.pairs()[p].a;
      const SschView moving = lifted_a ? ws.pair_volume_b(pi) : ws.pair_volume_a(pi);
      double least = INFINITY;
      for (const auto& piece : lifted_pieces(t.model, ws, pi)) least = std::min(least, ssch_distance(piece.volume, moving).lower_bound);
      EXPECT_NEAR(ws.pairs()[p].distance.lower_bound, least, 1e-9 * (1 + least)) << "trial " << trial << " pair " << p;
      EXPECT_GT(least, ssch_distance(ws.pair_volume_a(pi), ws.pair_volume_b(pi)).lower_bound);
    }
  }
  EXPECT_GE(used, 2);  // not vacuous: the pieces decided some pairs
}


// A mobile base on a planar input: location, orientation and vehicle joints, the vehicle
// swept by `vehicle_op`; a box on the base and a wall 1 m to its left (+y).
Model planar_base(const std::string& vehicle_op) {
  ModelBuilder b("world", "planar base");
  testing::add_planar_base(b, "world", vehicle_op);
  b.add_body("base", "base", testing::cube(0.2));
  Ssch wall = testing::cube(0.05);
  for (Vec3& p : wall.points) p += Vec3(0.0, 1.0, 0.0);
  b.add_body("wall", "world", wall);
  PairFilter filter;
  filter.allowed = {{"base", "wall"}};  // the base's link is the world's child
  b.set_pair_filter(filter);
  b.set_safety_distance(0.01);
  return b.build();
}

// Travelling sideways towards the wall at 2 m/s: braking takes it 2 m, into the wall.
State sideways(const Model& m, double phi) {
  State s = State::null(m);
  InputState& x = s.inputs[m.find_input("base")];
  x.mode = InputState::Mode::Pose;
  x.from_velocity = true;
  x.linear_velocity = 2.0;
  x.phi = {phi, phi};
  return s;
}

// A vehicle operation that sweeps travel along the heading only would miss the sideways
// motion the state describes (its volumes equal those of driving forward), so the cycle
// refuses the state, naming the input and the operation.
TEST(Monitor, SidewaysTravelIsRefusedByAVehicleOperationThatCannotSweepIt) {
  for (const char* type : {"vehicle_circ:2", "vehicle_x"}) {
    const Model m = planar_base(type);
    Workspace ws(m);
    const CycleResult r = run_cycle(m, sideways(m, M_PI / 2), ws);
    EXPECT_EQ(r.error, StateError::UnsupportedMotion) << type;
    EXPECT_EQ(r.verdict, Verdict::Stop) << type;
    EXPECT_EQ(r.error_input, m.find_input("base"));
    const std::string message = describe_error(m, r);
    EXPECT_NE(message.find("joint 'base'"), std::string::npos) << message;
    EXPECT_NE(message.find(std::string("'") + type + "'"), std::string::npos) << message;
    EXPECT_NE(message.find("omnidirectional"), std::string::npos) << message;
    // Along the heading (phi = 0) it is the operation's own motion: swept, and safe (the wall is to the side).
    const CycleResult ahead = run_cycle(m, sideways(m, 0.0), ws);
    EXPECT_EQ(ahead.error, StateError::None) << type;
    EXPECT_EQ(ahead.verdict, Verdict::Safe) << type;
    ASSERT_EQ(m.pairs().size(), 1u);
  }
  // An omnidirectional operation sweeps the sideways travel: no error, and it reaches the wall.
  for (const char* type : {"vehicle_circ_omni:2", "vehicle_x_omni"}) {
    const Model m = planar_base(type);
    Workspace ws(m);
    const CycleResult r = run_cycle(m, sideways(m, M_PI / 2), ws);
    EXPECT_EQ(r.error, StateError::None) << type << ": " << describe_error(m, r);
    EXPECT_EQ(r.verdict, Verdict::Stop) << type;
  }
}

}  // namespace
}  // namespace kinsweep
