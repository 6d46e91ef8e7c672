// The time-budgeted distance update: every pair ends the cycle with a certified lower
// bound, refined pairs are exact, and the verdict stays conservative at any budget.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "support/allocation_count.hpp"
#include "support/models.hpp"
#include "support/random_tree.hpp"
#include "support/sampling.hpp"

namespace kinsweep {
namespace {

Model panda() { return testing::panda_primitives(); }

State random_state(testing::Rng& rng, const Model& m) {
  State s = State::null(m);
  for (std::size_t i = 0; i < m.inputs().size(); ++i) {
    s.inputs[i].mode = InputState::Mode::Interval;
    const Interval lim = m.inputs()[i].limits.value_or(Interval{-1, 1});
    const double lo = testing::uniform(rng, lim.lo, lim.hi);
    s.inputs[i].interval = {lo, std::min(lim.hi, lo + testing::uniform(rng, 0, 0.4))};
  }
  return s;
}

TEST(Budget, LowerBoundsNeverExceedExactDistances) {
  const Model m = panda();
  Workspace exact(m), bounded(m);
  testing::Rng rng(5);
  long pairs = 0, bound_only = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const State s = random_state(rng, m);
    const CycleResult full = run_cycle(m, s, exact);
    ASSERT_EQ(full.pairs_bounded, 0);
    for (int refinements : {0, 1, 5}) {
      CycleOptions o;
      o.max_refinements = refinements;
      const CycleResult r = run_cycle(m, s, bounded, o);
      EXPECT_EQ(r.pairs_converged + r.pairs_bounded, static_cast<int>(m.pairs().size()));
      EXPECT_LE(r.pairs_converged, refinements);
      for (const PairIndex p : indices<PairIndex>(m.pairs().size())) {
        const DistanceResult& d = bounded.pairs()[p].distance;
        const double truth = exact.pairs()[p].distance.distance;
        if (is_exact(d.status)) {
          EXPECT_NEAR(d.distance, truth, 1e-9);
        } else {
          EXPECT_LE(d.distance, truth + 1e-12) << "pair " << p;
          ++bound_only;
        }
        ++pairs;
      }
      // Conservative verdict: a bound-only cycle never says safe when the exact one stops.
      if (full.verdict == Verdict::Stop) EXPECT_EQ(r.verdict, Verdict::Stop);
    }
  }
  EXPECT_GT(bound_only, pairs / 2);
}

// justin_like with its mobile base: the environment is lifted into base_link, where the
// wall and the table are long, thin volumes. Unrefined bounds (sphere and box) stay below
// the exact distances, and the box clears pairs the sphere cannot.
TEST(Budget, BoxBoundsAreCertifiedAndClearThinVolumes) {
  const Model m = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  const State posture = load_state(std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json", m);
  Workspace exact(m), bounded(m);
  testing::Rng rng(17);
  long pairs = 0, box_better = 0;
  for (int trial = 0; trial < 20; ++trial) {
    State s = posture;
    for (InputState& x : s.inputs)
      if (x.mode == InputState::Mode::Interval) {
        const double shift = testing::uniform(rng, -0.3, 0.3);
        x.interval = {x.interval.lo + shift, x.interval.hi + shift};
      }
    ASSERT_EQ(run_cycle(m, s, exact).error, StateError::None);
    CycleOptions o;
    o.max_refinements = 0;
    run_cycle(m, s, bounded, o);
    for (const PairIndex p : indices<PairIndex>(m.pairs().size())) {
      const double lower = bounded.pairs()[p].distance.lower_bound;
      EXPECT_LE(lower, exact.pairs()[p].distance.distance + 1e-12) << "trial " << trial << " pair " << p;
      const BoundingSphere &a = bounded.pair_bounds_a(p), &b = bounded.pair_bounds_b(p);
      const double sphere = (b.center - a.center).norm() - a.radius - b.radius;
      if (lower > std::max(sphere, 0.0) + 1e-9) ++box_better;
      ++pairs;
    }
  }
  std::printf("box bounds: tighter than the sphere in %ld of %ld pairs\n", box_better, pairs);
  EXPECT_GT(box_better, pairs / 20);
}

TEST(Budget, RefinesSmallestLowerBoundFirst) {
  const Model m = panda();
  Workspace ws(m);
  testing::Rng rng(6);
  const State s = random_state(rng, m);
  run_cycle(m, s, ws);  // warm start
  CycleOptions o;
  o.max_refinements = 3;
  const CycleResult r = run_cycle(m, s, ws, o);
  double max_refined = 0, min_unrefined = 1e9;
  for (const PairResult& p : ws.pairs()) {
    if (is_exact(p.distance.status)) max_refined = std::max(max_refined, p.distance.distance);
    else min_unrefined = std::min(min_unrefined, p.distance.distance);
  }
  EXPECT_EQ(r.pairs_converged, 3);
  // The unrefined pairs' bounds are no smaller than the bounds the refined ones started with,
  // so in particular the global minimum is among the refined pairs or is a bound.
  EXPECT_LE(r.min_distance, min_unrefined);
}

TEST(Budget, RefineBelowSkipsFarPairsButKeepsTheVerdict) {
  const Model m = panda();
  Workspace a(m), b(m);
  testing::Rng rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const State s = random_state(rng, m);
    CycleOptions o;
    o.refine_below = m.safety_distance() + 0.05;
    const CycleResult full = run_cycle(m, s, a);
    const CycleResult fast = run_cycle(m, s, b, o);
    EXPECT_EQ(full.verdict, fast.verdict);
  }
}

// CycleOptions::verdict_only: the same verdict as the full cycle on random trees (with
// lifted pairs on mobile ones) and the Panda, every bound at most the full cycle's exact
// distance, fewer refinements where a pair settles a STOP, and no allocation.
TEST(Budget, VerdictOnlyKeepsTheVerdictAndCertifiedBounds) {
  testing::Rng rng(9);
  long settled = 0, stops = 0, saved = 0;
  for (int trial = 0; trial < 120; ++trial) {
    testing::RandomTree t = trial % 4 == 3 ? testing::RandomTree{panda(), random_state(rng, panda())}
                                           : testing::make_tree(rng, 3 + trial % 5, trial % 2 == 1);
    Workspace a(t.model), b(t.model);
    CycleOptions o;
    o.verdict_only = true;
    const CycleResult full = run_cycle(t.model, t.state, a);
    run_cycle(t.model, t.state, b, o);  // warm, as a running monitor is
    const long before = testing::allocations.load();
    const CycleResult fast = run_cycle(t.model, t.state, b, o);
    ASSERT_EQ(testing::allocations.load() - before, 0) << "trial " << trial;
    ASSERT_EQ(full.verdict, fast.verdict) << "trial " << trial;
    for (const PairIndex p : indices<PairIndex>(a.pairs().size()))
      ASSERT_LE(b.pairs()[p].distance.lower_bound, a.pairs()[p].distance.distance + 1e-12) << "trial " << trial;
    stops += full.verdict == Verdict::Stop;
    settled += fast.pairs_bounded > 0;
    saved += full.pairs_converged - fast.pairs_converged;
  }
  std::printf("verdict only: %ld of %ld STOP cycles settled early, %ld refinements saved\n", settled, stops, saved);
  EXPECT_GT(settled, stops / 3);  // not vacuous: STOP cycles end early
  EXPECT_GT(saved, 0);
}

TEST(Budget, WallClockBudgetStillCertifiesEveryPair) {
  const Model m = panda();
  Workspace ws(m);
  testing::Rng rng(8);
  CycleOptions o;
  o.budget_us = 1.0;  // far too little to refine everything
  const CycleResult r = run_cycle(m, random_state(rng, m), ws, o);
  EXPECT_EQ(r.pairs_converged + r.pairs_bounded, static_cast<int>(m.pairs().size()));
}

// The budget is checked before every refinement and nowhere skipped: with a clock that
// advances 10 µs per reading, a 35 µs budget allows readings at 10, 20, 30 after the start
// at 0, so exactly three pairs are refined, the nearest three, and every other pair keeps
// a certified bound. This is what bounds a cycle by B plus one GJK run (docs/realtime.md).
double g_fake_us = 0.0;
double fake_clock() { return g_fake_us += 10.0; }

TEST(Budget, RefinementStopsAtTheFirstReadingPastTheBudget) {
  const Model m = panda();
  Workspace ws(m);
  testing::Rng rng(21);
  CycleOptions o;
  o.budget_us = 35.0;
  o.clock_us = &fake_clock;
  for (int trial = 0; trial < 20; ++trial) {
    g_fake_us = 0.0;
    const CycleResult r = run_cycle(m, random_state(rng, m), ws, o);
    ASSERT_EQ(r.error, StateError::None);
    EXPECT_EQ(r.pairs_converged, 3) << "trial " << trial;
    EXPECT_EQ(r.pairs_converged + r.pairs_bounded, static_cast<int>(m.pairs().size()));
    // The refined pairs are those with the smallest lower bounds.
    double worst_refined = 0.0, best_unrefined = std::numeric_limits<double>::infinity();
    const auto lower = ws.pair_lower_bounds();
    for (const PairIndex p : indices<PairIndex>(m.pairs().size())) {
      if (is_exact(ws.pairs()[p].distance.status)) worst_refined = std::max(worst_refined, lower[p]);
      else best_unrefined = std::min(best_unrefined, lower[p]);
    }
    EXPECT_LE(worst_refined, best_unrefined) << "trial " << trial;
  }
}

}  // namespace
}  // namespace kinsweep
