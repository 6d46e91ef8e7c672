// Swept-distance Jacobians: central finite differences of the full cycle's pair
// distances in every 1-DOF input's position and velocity, on random braking states of
// shared robots (non-differentiable samples detected and counted), and the flags.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/swept_jacobian.hpp"
#include "support/allocation_count.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

using testing::Rng;
using testing::uniform;

// Every 1-DOF input at a random position within its limits, moving at up to `speed`.
State random_braking_state(Rng& rng, const Model& model, double speed) {
  State s = State::null(model);
  for (std::size_t i = 0; i < model.inputs().size(); ++i) {
    const Input& input = model.inputs()[i];
    if (input.kind != InputKind::OneDof) continue;
    const Interval l = input.limits.value_or(Interval{-M_PI, M_PI});
    s.inputs[i].mode = InputState::Mode::PositionVelocity;
    const double lo = std::max(l.lo, -M_PI), hi = std::min(l.hi, M_PI), margin = 0.1 * (hi - lo);
    s.inputs[i].position = uniform(rng, lo + margin, hi - margin);
    s.inputs[i].velocity = uniform(rng, -speed, speed);
  }
  return s;
}

struct FdStats {
  long candidates = 0, checked = 0, skipped = 0, other_bound = 0, lifted = 0;
  long penetration = 0, not_unique = 0, kink = 0, unsupported = 0;
  long entries = 0;
  double worst = 0.0;
};

// The cycle's distance of every pair at `state` (NaN where not exact).
std::vector<double> cycle_distances(const Model& model, const State& state, Workspace& ws) {
  run_cycle(model, state, ws);
  std::vector<double> d(model.pairs().size());
  for (std::size_t p = 0; p < d.size(); ++p)
    d[p] = is_exact(ws.pairs()[p].distance.status) ? ws.pairs()[p].distance.distance : std::nan("");
  return d;
}

void check_against_cycle(const Model& model, const State& state, Workspace& ws, Workspace& fd_ws,
                         SweptJacobianWorkspace& sjws, FdStats& stats) {
  run_cycle(model, state, ws);
  swept_distance_jacobians(model, state, ws, sjws);
  const std::size_t pairs = model.pairs().size(), n = model.inputs().size();
  // diff[s][q][p * n + i]: central difference of pair p in input i's position (q = 0) or
  // velocity (q = 1) at step h / (s + 1).
  const double h = 1e-5;
  std::vector<double> diff[2][2];
  for (auto& s : diff)
    for (auto& q : s) q.assign(pairs * n, 0.0);
  std::vector<char> smooth(pairs * n * 2, 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (state.inputs[i].mode != InputState::Mode::PositionVelocity) continue;
    for (int q = 0; q < 2; ++q)
      for (int s = 0; s < 2; ++s) {
        const double step = h / (s + 1);
        State plus = state, minus = state;
        (q == 0 ? plus.inputs[i].position : plus.inputs[i].velocity) += step;
        (q == 0 ? minus.inputs[i].position : minus.inputs[i].velocity) -= step;
        const std::vector<double> dp = cycle_distances(model, plus, fd_ws), dm = cycle_distances(model, minus, fd_ws);
        for (std::size_t p = 0; p < pairs; ++p) {
          if (std::isnan(dp[p]) || std::isnan(dm[p])) smooth[(p * n + i) * 2 + q] = 0;
          diff[s][q][p * n + i] = (dp[p] - dm[p]) / (2 * step);
        }
      }
  }
  const double floor = 1e-3;
  for (const PairIndex p : indices<PairIndex>(pairs)) {
    const SweptPairJacobian& r = sjws.pairs()[p];
    stats.penetration += r.status == JacobianStatus::Penetration;
    stats.not_unique += r.status == JacobianStatus::NotUnique;
    stats.kink += r.status == JacobianStatus::Kink;
    stats.unsupported += r.status == JacobianStatus::Unsupported;
    if (r.status != JacobianStatus::Defined) {
      for (double g : sjws.d_position(p)) EXPECT_TRUE(std::isnan(g)) << "no value where undefined";
      continue;
    }
    if (!r.is_cycle_distance) {
      ++stats.other_bound;  // the cycle reported another bound for it (none on these robots)
      continue;
    }
    EXPECT_NEAR(r.distance, ws.pairs()[p].distance.distance, 1e-9);
    ++stats.candidates;
    bool ok = true;
    for (std::size_t i = 0; i < n; ++i)
      for (int q = 0; q < 2; ++q) {
        const double d1 = diff[0][q][p * n + i], d2 = diff[1][q][p * n + i];
        if (!smooth[(p * n + i) * 2 + q] || std::abs(d1 - d2) > 2e-6 * std::max({std::abs(d1), std::abs(d2), floor})) ok = false;
      }
    if (!ok) {
      ++stats.skipped;
      continue;
    }
    ++stats.checked;
    stats.lifted += ws.pair_lifted(p);
    for (std::size_t i = 0; i < n; ++i)
      for (int q = 0; q < 2; ++q) {
        if (model.inputs()[i].kind != InputKind::OneDof) {
          // The base is held: NaN where it moves the pair (a lifted pair), else 0.
          const double g = (q == 0 ? sjws.d_position(p) : sjws.d_velocity(p))[i];
          EXPECT_TRUE(ws.pair_lifted(p) ? std::isnan(g) : g == 0.0) << model.inputs()[i].name;
          continue;
        }
        const double g = (q == 0 ? sjws.d_position(p) : sjws.d_velocity(p))[i], fd = diff[1][q][p * n + i];
        const double err = std::abs(g - fd) / std::max({std::abs(g), std::abs(fd), floor});
        stats.worst = std::max(stats.worst, err);
        ++stats.entries;
        EXPECT_LE(err, 1e-6) << model.name() << ": pair " << model.bodies()[model.pairs()[p].a].name << " - "
                             << model.bodies()[model.pairs()[p].b].name << ", input " << model.inputs()[i].name
                             << (q == 0 ? " position" : " velocity") << ": analytic " << g << ", differences " << fd;
      }
  }
}

TEST(SweptJacobian, MatchesCentralDifferencesOfTheCycle) {
  const std::string data = KINSWEEP_TEST_DATA;
  struct Robot {
    const char* name;
    std::string path;
    int states;
    long min_checked;
  };
  const Robot robots[] = {
      {"panda", data + "/panda/panda.fitted.yaml", 12, 100},
      {"ur5", data + "/ur5/ur5.fitted.yaml", 12, 40},
      {"justin_like", std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml", 4, 200},
  };
  Rng rng(15);
  for (const Robot& robot : robots) {
    std::vector<std::string> warnings;
    LoadOptions options;
    options.warnings = &warnings;
    const Model model = load_model(robot.path, options);
    Workspace ws(model), fd_ws(model);
    SweptJacobianWorkspace sjws(model, ws);
    FdStats stats;
    for (int k = 0; k < robot.states; ++k)
      check_against_cycle(model, random_braking_state(rng, model, 0.4), ws, fd_ws, sjws, stats);
    std::printf("%-12s %5ld defined: %5ld checked (%ld lifted), %3ld skipped (not smooth within the step), %ld another "
                "bound; flagged: %4ld penetration, %3ld not unique, %3ld kink, %4ld unsupported; %6ld entries, worst "
                "relative error %.1e\n",
                robot.name, stats.candidates, stats.checked, stats.lifted, stats.skipped, stats.other_bound, stats.penetration,
                stats.not_unique, stats.kink, stats.unsupported, stats.entries, stats.worst);
    EXPECT_GE(stats.checked, robot.min_checked) << robot.name;
    EXPECT_GE(stats.checked, 0.9 * static_cast<double>(stats.candidates)) << robot.name << ": too many skipped";
  }
}

// A pair of the robot with the environment is checked below the base (lifted): the arm's
// gradient is given, the base held (NaN). Checked in the world frame instead, the
// vehicle's operation is on its path, which gives no derivatives. An input given as an
// interval has no position or velocity.
TEST(SweptJacobian, FlagsWhatItDoesNotDifferentiate) {
  const Model model = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  WorkspaceOptions unlifted;
  unlifted.lift_fixed_bodies = false;
  Workspace ws(model), ws_world(model, unlifted);
  SweptJacobianWorkspace sjws(model, ws), sjws_world(model, ws_world);
  Rng rng(16);
  State state = random_braking_state(rng, model, 0.4);
  run_cycle(model, state, ws);
  run_cycle(model, state, ws_world);
  SweptJacobianResult r = swept_distance_jacobians(model, state, ws, sjws);
  swept_distance_jacobians(model, state, ws_world, sjws_world);
  std::size_t vehicle = 0;
  while (model.inputs()[vehicle].kind == InputKind::OneDof) ++vehicle;
  long lifted_defined = 0, world_unsupported = 0, defined = 0;
  for (const PairIndex p : indices<PairIndex>(model.pairs().size())) {
    const bool environment = model.moves_in_root(model.pairs()[p].a) != model.moves_in_root(model.pairs()[p].b);
    if (sjws.pairs()[p].status == JacobianStatus::Defined) {
      ++defined;
      EXPECT_EQ(std::isnan(sjws.d_velocity(p)[vehicle]), environment);
      lifted_defined += environment;
    }
    if (environment) {
      const JacobianStatus s = sjws_world.pairs()[p].status;
      EXPECT_TRUE(s == JacobianStatus::Unsupported || s == JacobianStatus::Penetration || s == JacobianStatus::NotComputed);
      world_unsupported += s == JacobianStatus::Unsupported;
    }
  }
  EXPECT_GT(lifted_defined, 50);
  EXPECT_GT(world_unsupported, 50);
  EXPECT_EQ(r.pairs_defined, defined);
  // Every 1-DOF input given as an interval instead: only the pairs that no 1-DOF joint
  // moves (the base against the environment, below it) keep a gradient, which is 0.
  for (std::size_t i = 0; i < model.inputs().size(); ++i)
    if (model.inputs()[i].kind == InputKind::OneDof) {
      const double q = state.inputs[i].position;
      state.inputs[i].mode = InputState::Mode::Interval;
      state.inputs[i].interval = {q - 0.01, q + 0.01};
    }
  run_cycle(model, state, ws);
  swept_distance_jacobians(model, state, ws, sjws);
  long unsupported = 0;
  for (const PairIndex p : indices<PairIndex>(model.pairs().size())) {
    const JacobianStatus s = sjws.pairs()[p].status;
    unsupported += s == JacobianStatus::Unsupported;
    if (s != JacobianStatus::Defined) continue;
    for (std::size_t i = 0; i < vehicle; ++i) EXPECT_EQ(sjws.d_velocity(p)[i], 0.0);
    const BodyPair& pair = model.pairs()[p];
    for (const BodyIndex body : {pair.a, pair.b})
      for (int l = 0; l < model.path_level(body, pair.frame); ++l)
        EXPECT_NE(model.joint(model.path_joint(body, l)).kind, JointKind::Revolute) << model.bodies()[body].name;
  }
  EXPECT_GT(unsupported, 100);
}

// A joint at rest with no velocity uncertainty: its interval is a point, which grows on
// one side only.
TEST(SweptJacobian, FlagsAJointAtRestWithoutUncertainty) {
  const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/panda/panda.fitted.yaml");  // no uncertainty
  Workspace ws(model);
  SweptJacobianWorkspace sjws(model, ws);
  Rng rng(17);
  State state = random_braking_state(rng, model, 0.4);
  for (InputState& s : state.inputs) s.velocity = 0.0;
  run_cycle(model, state, ws);
  const SweptJacobianResult r = swept_distance_jacobians(model, state, ws, sjws);
  EXPECT_EQ(r.pairs_defined, 0);
  long kinks = 0;
  for (const SweptPairJacobian& p : sjws.pairs()) kinks += p.status == JacobianStatus::Kink;
  EXPECT_GT(kinks, 0);
}

TEST(SweptJacobian, NonFiniteStateNamesTheInput) {
  const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/panda/panda.fitted.yaml");
  Workspace ws(model);
  SweptJacobianWorkspace sjws(model, ws);
  Rng rng(19);
  State state = random_braking_state(rng, model, 0.4);
  run_cycle(model, state, ws);
  EXPECT_GT(swept_distance_jacobians(model, state, ws, sjws).pairs_defined, 0);
  state.inputs[2].velocity = std::nan("");
  const SweptJacobianResult r = swept_distance_jacobians(model, state, ws, sjws);
  EXPECT_EQ(r.error, StateError::NonFinite);
  EXPECT_EQ(r.pairs_defined, 0);
  EXPECT_EQ(describe_error(model, r), "joint 'panda_joint3': NaN or infinite value");
  for (const SweptPairJacobian& p : sjws.pairs()) EXPECT_EQ(p.status, JacobianStatus::NotComputed);
  State wrong = state;
  wrong.inputs.pop_back();
  EXPECT_EQ(swept_distance_jacobians(model, wrong, ws, sjws).error, StateError::WrongSize);
}

TEST(SweptJacobian, DoesNotAllocate) {
  const Model model = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  Workspace ws(model);
  SweptJacobianWorkspace sjws(model, ws);
  Rng rng(18);
  const State state = random_braking_state(rng, model, 0.4);
  run_cycle(model, state, ws);
  swept_distance_jacobians(model, state, ws, sjws);  // warm
  const long before = testing::allocations.load();
  const SweptJacobianResult r = swept_distance_jacobians(model, state, ws, sjws);
  EXPECT_EQ(testing::allocations.load() - before, 0);
  EXPECT_GT(r.pairs_defined, 0);
}

}  // namespace
}  // namespace kinsweep
