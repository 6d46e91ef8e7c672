// Certified refinement by subdivision (monitor/subdivision.hpp) against brute force on
// random trees: the single-body sweep reproduces the cycle's, every sampled configuration
// of a sub-box lies inside that sub-box's volume, no sampled configuration of the whole
// motion box comes nearer than a subdivided pair's bound, and the cycle stays
// allocation-free and deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/chain_sweep.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "support/allocation_count.hpp"
#include "support/models.hpp"
#include "support/random_tree.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using namespace kinsweep::testing;

// The exact distance of pair `pair` in one configuration sampled from `motions`.
double sampled_distance(Rng& rng, const Model& model, std::span<const JointMotion> motions, int pair) {
  const auto joints = model.joints();
  std::vector<Isometry> config(joints.size(), Isometry::Identity());
  for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], motions[j]);
  const BodyPair& bp = model.pairs()[static_cast<std::size_t>(pair)];
  const Ssch a = placed(model, bp.a, config), b = placed(model, bp.b, config);
  return std::max(0.0, reference_hull_distance(a.points, b.points).distance - a.radius - b.radius);
}

CycleOptions subdivided(int boxes) {
  CycleOptions o;
  o.subdivision.max_boxes = boxes;
  o.subdivision.max_boxes_per_cycle = -1;
  return o;
}

TEST(ChainSweep, ReproducesTheCycleSweep) {
  Rng rng(71);
  int compared = 0;
  for (int trial = 0; trial < 40; ++trial) {
    RandomTree t = make_tree(rng, 2 + trial % 6, trial % 2 == 1);
    // Without the on-demand fill, the chain sweep is the cycle's composition bit for bit.
    Workspace ws(t.model, WorkspaceOptions{.fill_on_demand = false, .volumes = VolumeSet::Every, .lift_fixed_bodies = false});
    ASSERT_EQ(run_cycle(t.model, t.state, ws).error, StateError::None);
    for (const BodyIndex body : indices<BodyIndex>(t.model.bodies().size()))
      for (int level = 0; level < ws.levels(body); ++level) {
        const SschView a = ws.volume(body, level);
        const SschView b = ws.chain_sweep().sweep(t.model, ws, body, level, ws.motions(), trial % 2);
        ASSERT_EQ(a.points.size(), b.points.size());
        for (std::size_t k = 0; k < a.points.size(); ++k) ASSERT_EQ(a.points[k], b.points[k]);
        ASSERT_EQ(a.radius, b.radius);
        ++compared;
      }
  }
  EXPECT_GT(compared, 200);
}

// A sub-box: each 1-DOF interval, and each vehicle's part of its arcs and its heading
// change, shrunk to a random sub-interval (sometimes a point, sometimes an end of the
// interval), as the subdivision's halvings produce.
std::vector<JointMotion> random_sub_box(Rng& rng, const Model& model, std::span<const JointMotion> box) {
  std::vector<JointMotion> sub(box.begin(), box.end());
  for (std::size_t j = 0; j < sub.size(); ++j) {
    const JointKind k = model.joints()[j].kind;
    if (k != JointKind::Revolute && k != JointKind::Prismatic && k != JointKind::Vehicle) continue;
    Interval& q = k != JointKind::Vehicle ? sub[j].q : rng() % 2 ? sub[j].fraction : sub[j].alpha;
    const double w = q.hi - q.lo;
    const int cut = static_cast<int>(rng() % 4);
    if (cut == 0) continue;
    const double a = q.lo + w * uniform(rng, 0, 1), b = q.lo + w * uniform(rng, 0, 1);
    q = cut == 1 ? Interval{std::min(a, b), std::max(a, b)} : cut == 2 ? Interval{q.lo, q.lo + 0.5 * w} : Interval{a, a};
  }
  return sub;
}

TEST(Subdivision, EverySampledConfigurationOfASubBoxLiesInsideItsVolume) {
  Rng rng(72);
  long samples = 0, near_boundary = 0;
  double worst = -1e9;
  const int per_volume = scaled(25, 5);
  for (int trial = 0; trial < 40; ++trial) {
    RandomTree t = make_tree(rng, 2 + trial % 6, trial % 3 == 2);
    Workspace ws(t.model, WorkspaceOptions{.volumes = VolumeSet::Every});
    ASSERT_EQ(run_cycle(t.model, t.state, ws).error, StateError::None);
    const std::vector<JointMotion> sub = random_sub_box(rng, t.model, ws.motions());
    const auto joints = t.model.joints();
    for (const BodyIndex body : indices<BodyIndex>(t.model.bodies().size())) {
      const auto path = t.model.body_path(body);
      for (int level = 1; level < ws.levels(body); ++level) {
        const SschView v = ws.chain_sweep().sweep(t.model, ws, body, level, sub, 0);
        const double scale = 1.0 + v.radius;
        for (int k = 0; k < per_volume; ++k) {
          std::vector<Isometry> config(joints.size(), Isometry::Identity());
          for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], sub[j]);
          const Vec3 p = forward(t.model, path, level, config, sample_body_point(rng, t.model.bodies()[body].shape));
          const double excess = reference_point_hull_distance(v.points, p).distance - v.radius;
          ASSERT_LE(excess, 1e-9 * scale) << "trial " << trial << " body " << body << " level " << level;
          worst = std::max(worst, excess);
          ++samples;
          if (excess > -0.02 * scale) ++near_boundary;
        }
      }
    }
  }
  std::printf("sub-box volumes: %ld samples, worst excess %.3e m, %.1f%% within 2%% of the boundary\n", samples, worst,
              100.0 * near_boundary / std::max(samples, 1L));
  EXPECT_GT(samples, 100L * per_volume);
  EXPECT_GT(near_boundary, samples / 100);  // not vacuous: the samples reach the boundary
}

// No sampled configuration of the whole motion box brings a subdivided pair nearer
// than its bound; and the subdivision clears pairs the one-shot sweep stops for.
TEST(Subdivision, SubdividedBoundsAreAtMostTheSampledDistance) {
  Rng rng(73);
  long checks = 0, subdivided_pairs = 0, raised = 0, cleared = 0, stops_one_shot = 0, stops_subdivided = 0;
  double gained = 0.0;
  const int per_pair = scaled(200, 20);
  for (int trial = 0; trial < 80; ++trial) {
    RandomTree t = make_tree(rng, 2 + trial % 5, trial % 4 == 3);
    Workspace one(t.model), ws(t.model);
    const CycleResult r1 = run_cycle(t.model, t.state, one);
    ASSERT_EQ(r1.error, StateError::None);
    const CycleResult r = run_cycle(t.model, t.state, ws, subdivided(64));
    stops_one_shot += r1.verdict == Verdict::Stop;
    stops_subdivided += r.verdict == Verdict::Stop;
    // Never safe where the subdivision found nothing: a SAFE verdict needs every pair cleared.
    if (r.verdict == Verdict::Safe) {
      for (const PairResult& pr : ws.pairs()) ASSERT_GT(pr.distance.lower_bound, t.model.safety_distance());
    }
    const auto pairs = t.model.pairs();
    for (const PairIndex p : indices<PairIndex>(pairs.size())) {
      const PairResult& pr = ws.pairs()[p];
      if (pr.subdivision_boxes == 0) continue;
      ++subdivided_pairs;
      if (pr.in_common_frame) EXPECT_EQ(ws.distance_frame(p), pairs[p].frame);
      const double reported = pr.distance.lower_bound;
      if (reported > one.pairs()[p].distance.lower_bound + 1e-12) ++raised, gained += reported - one.pairs()[p].distance.lower_bound;
      if (reported > t.model.safety_distance()) ++cleared;
      for (int k = 0; k < per_pair; ++k) {
        const double exact = sampled_distance(rng, t.model, ws.motions(), p);
        ASSERT_GE(exact, reported - 1e-9 * (1.0 + exact)) << "trial " << trial << " pair " << p;
        ++checks;
      }
    }
  }
  std::printf("subdivision: %ld pairs subdivided, %ld raised (mean +%.4f m), %ld cleared; stops %ld one-shot, %ld "
              "subdivided; %ld distance checks\n",
              subdivided_pairs, raised, gained / std::max(raised, 1L), cleared, stops_one_shot, stops_subdivided, checks);
  EXPECT_LE(stops_subdivided, stops_one_shot);
  EXPECT_GE(subdivided_pairs, 15);
  EXPECT_GT(raised, subdivided_pairs / 4);  // not vacuous: the subdivision tightens
  EXPECT_GT(cleared, 0);
}

// A Panda arm folded near its own link: more sub-boxes never lower the bound, and the
// bound approaches the sampled distance.
TEST(Subdivision, ConvergesTowardTheSampledDistanceOnThePanda) {
  const Model model = panda_primitives();
  Workspace ws(model);
  State s = State::null(model);
  const double posture[] = {0.0, 0.3, 0.0, -2.6, 0.0, 2.9, 0.8};
  for (std::size_t i = 0; i < 7 && i < s.inputs.size(); ++i) {
    s.inputs[i].mode = InputState::Mode::Interval;
    s.inputs[i].interval = {posture[i] - 0.25, posture[i] + 0.25};
  }
  const CycleResult one = run_cycle(model, s, ws);
  ASSERT_EQ(one.error, StateError::None);
  PairIndex p;  // the nearest pair that subdivision can split: both bodies move
  for (const PairIndex i : indices<PairIndex>(model.pairs().size()))
    if (ws.pair_level_a(i) + ws.pair_level_b(i) > 0 && (p < 0 || ws.pairs()[i].distance.lower_bound < ws.pairs()[p].distance.lower_bound))
      p = i;
  ASSERT_GE(p, 0);
  double last = -1.0;
  for (const int boxes : {1, 4, 16, 64, 256}) {
    SubdivisionOptions o;
    o.max_boxes = boxes;
    const SubdivisionResult r = subdivide_pair(model, ws, p, 1e9, o, boxes, 1e300, nullptr);
    EXPECT_LE(r.boxes, boxes);
    EXPECT_GE(r.lower_bound, last - 1e-12) << boxes;  // the best-first split only refines
    last = r.lower_bound;
  }
  EXPECT_GT(last, ws.pairs()[p].distance.lower_bound);
}

TEST(Subdivision, CycleAllocatesNothingAndIsDeterministic) {
  Rng rng(74);
  int subdivided_cycles = 0;
  for (int trial = 0; trial < 30; ++trial) {
    RandomTree t = make_tree(rng, 3 + trial % 4, trial % 2 == 1);
    Workspace a(t.model), b(t.model);
    const CycleOptions o = subdivided(32);
    run_cycle(t.model, t.state, a, o);  // warm: caches as a running monitor has them
    run_cycle(t.model, t.state, b, o);
    const long before = allocations.load();
    const CycleResult ra = run_cycle(t.model, t.state, a, o);
    EXPECT_EQ(allocations.load() - before, 0) << "trial " << trial;
    const CycleResult rb = run_cycle(t.model, t.state, b, o);
    EXPECT_EQ(ra.verdict, rb.verdict);
    EXPECT_EQ(ra.subdivision_boxes, rb.subdivision_boxes);
    for (const PairIndex p : indices<PairIndex>(a.pairs().size())) EXPECT_EQ(a.pairs()[p].distance.lower_bound, b.pairs()[p].distance.lower_bound);
    subdivided_cycles += ra.pairs_subdivided > 0;
  }
  EXPECT_GT(subdivided_cycles, 3);
}

// One tree's cycle under two option sets, each in a workspace of its own.
struct TwoCycles {
  Workspace a, b;
  CycleResult ra, rb;
  TwoCycles(const RandomTree& t, const CycleOptions& oa, const CycleOptions& ob)
      : a(t.model), b(t.model), ra(run_cycle(t.model, t.state, a, oa)), rb(run_cycle(t.model, t.state, b, ob)) {}
};

// CycleOptions::subdivide_every_stopping_pair: the pairs after the first one the boxes
// cannot clear are subdivided too. The verdict is the same, no bound falls (each pair keeps
// the larger of two certified bounds), and some rise.
TEST(Subdivision, EveryStoppingPairIsSubdividedOnRequest) {
  Rng rng(77);
  int raised = 0, more_pairs = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomTree t = make_tree(rng, 3 + trial % 4, trial % 2 == 1);
    const CycleOptions o = subdivided(32);
    CycleOptions every = o;
    every.subdivide_every_stopping_pair = true;
    const TwoCycles two(t, o, every);
    const Workspace &a = two.a, &b = two.b;
    const CycleResult &ra = two.ra, &rb = two.rb;
    EXPECT_EQ(ra.verdict, rb.verdict) << "trial " << trial;
    EXPECT_GE(rb.pairs_subdivided, ra.pairs_subdivided);
    more_pairs += rb.pairs_subdivided > ra.pairs_subdivided;
    for (const PairIndex p : indices<PairIndex>(a.pairs().size())) {
      const double la = a.pairs()[p].distance.lower_bound, lb = b.pairs()[p].distance.lower_bound;
      EXPECT_GE(lb, la) << "trial " << trial << " pair " << p;
      raised += lb > la;
    }
  }
  EXPECT_GT(more_pairs, 2);
  EXPECT_GT(raised, 2);
}

// SubdivisionOptions::reuse_chains: re-sweeping only the split joint's chain, from the
// volume entering it, gives every pair the bound, witnesses, boxes and depth that
// sweeping every box whole gives, bit for bit.
TEST(Subdivision, ReusedChainsGiveTheResultsOfWholeSweeps) {
  Rng rng(78);
  long compared = 0, deep = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomTree t = make_tree(rng, 3 + trial % 5, trial % 2 == 1);
    CycleOptions reuse = subdivided(64);
    reuse.subdivide_every_stopping_pair = true;
    reuse.subdivision.lifted_frame = false;  // the whole sweeps have no lifted check
    CycleOptions whole = reuse;
    whole.subdivision.reuse_chains = false;
    const TwoCycles two(t, reuse, whole);
    const Workspace &a = two.a, &b = two.b;
    const CycleResult &ra = two.ra, &rb = two.rb;
    ASSERT_EQ(ra.verdict, rb.verdict) << "trial " << trial;
    ASSERT_EQ(ra.subdivision_boxes, rb.subdivision_boxes) << "trial " << trial;
    for (const PairIndex p : indices<PairIndex>(a.pairs().size())) {
      const PairResult &x = a.pairs()[p], &y = b.pairs()[p];
      ASSERT_EQ(x.distance.lower_bound, y.distance.lower_bound) << "trial " << trial << " pair " << p;
      ASSERT_EQ(x.distance.witness_a, y.distance.witness_a);
      ASSERT_EQ(x.distance.witness_b, y.distance.witness_b);
      ASSERT_EQ(x.subdivision_boxes, y.subdivision_boxes);
      ASSERT_EQ(x.subdivision_depth, y.subdivision_depth);
      compared += x.subdivision_boxes > 0;
      deep += x.subdivision_depth >= 3;
    }
  }
  EXPECT_GT(compared, 20);
  EXPECT_GT(deep, 5);  // not vacuous: boxes split several times reuse their parents' chains
}

// SubdivisionOptions::lifted_frame on mobile bases with fixed obstacles: sub-boxes that
// split the arm are checked in the frame below the base, against the lifted obstacle and
// its pieces, first. No sampled configuration of the whole motion box comes nearer than
// a subdivided lifted pair's bound, and some pairs end with a bound from that frame.
TEST(Subdivision, LiftedPairsCheckedBelowTheBaseStayConservative) {
  Rng rng(79);
  long checks = 0, lifted_pairs = 0, in_pair_frame = 0, stops_on = 0, stops_off = 0;
  std::vector<double> gaps;  // per pair: the nearest sampled distance above the bound
  const int per_pair = scaled(200, 20);
  for (int trial = 0; trial < 120; ++trial) {
    RandomTree t = make_tree(rng, 2 + trial % 5, true);
    CycleOptions on = subdivided(64);
    on.subdivide_every_stopping_pair = true;
    CycleOptions off = on;
    off.subdivision.lifted_frame = false;
    const TwoCycles two(t, on, off);
    const Workspace& ws = two.a;
    stops_on += two.ra.verdict == Verdict::Stop;
    stops_off += two.rb.verdict == Verdict::Stop;
    if (two.ra.verdict == Verdict::Safe) {
      for (const PairResult& pr : ws.pairs()) ASSERT_GT(pr.distance.lower_bound, t.model.safety_distance());
    }
    const auto pairs = t.model.pairs();
    for (const PairIndex p : indices<PairIndex>(pairs.size())) {
      const PairResult& pr = ws.pairs()[p];
      if (pr.subdivision_boxes == 0 || !ws.pair_lifted(p)) continue;
      ++lifted_pairs;
      if (!pr.in_common_frame) {
        ++in_pair_frame;
        EXPECT_EQ(ws.distance_frame(p), ws.pair_frame(p));
      }
      const double reported = pr.distance.lower_bound;
      double nearest = std::numeric_limits<double>::infinity();
      for (int k = 0; k < per_pair; ++k) {
        const double exact = sampled_distance(rng, t.model, ws.motions(), p);
        ASSERT_GE(exact, reported - 1e-9 * (1.0 + exact)) << "trial " << trial << " pair " << p;
        nearest = std::min(nearest, exact);
        ++checks;
      }
      gaps.push_back(nearest - reported);
    }
  }
  std::sort(gaps.begin(), gaps.end());
  const double median_gap = gaps.empty() ? 0.0 : gaps[gaps.size() / 2];
  std::printf("lifted subdivision: %ld lifted pairs subdivided, %ld ending with a bound below the base; stops %ld "
              "with the lifted check, %ld without; %ld distance checks, sampled minus bound: least %.4f, median %.4f m\n",
              lifted_pairs, in_pair_frame, stops_on, stops_off, checks, gaps.empty() ? 0.0 : gaps.front(), median_gap);
  EXPECT_GE(lifted_pairs, 10);
  EXPECT_GT(in_pair_frame, 0);  // not vacuous: boxes are certified below the base
}

TEST(Subdivision, PerCycleBoxLimitBoundsTheWork) {
  Rng rng(75);
  for (int trial = 0; trial < 30; ++trial) {
    RandomTree t = make_tree(rng, 3 + trial % 4);
    Workspace ws(t.model);
    CycleOptions o = subdivided(64);
    o.subdivision.max_boxes_per_cycle = 9;
    const CycleResult r = run_cycle(t.model, t.state, ws, o);
    EXPECT_LE(r.subdivision_boxes, 9);
  }
  WorkspaceOptions bad;
  bad.subdivision_boxes = -1;
  const Model panda = panda_primitives();
  EXPECT_THROW((void)Workspace(panda, bad), Error);
}

// Without the point cap a sub-box's sweep has no bounded cost: no buffers, no
// subdivision, and a direct chain sweep is an unbounded volume (contact), never garbage.
TEST(Subdivision, IsOffWithoutThePointCap) {
  Rng rng(76);
  for (int trial = 0; trial < 10; ++trial) {
    RandomTree t = make_tree(rng, 3 + trial % 3);
    Workspace ws(t.model, WorkspaceOptions{.max_points_per_volume = 0});
    EXPECT_EQ(ws.subdivision().max_boxes, 0);
    const CycleResult r = run_cycle(t.model, t.state, ws, subdivided(64));
    EXPECT_EQ(r.pairs_subdivided, 0);
    EXPECT_EQ(r.subdivision_boxes, 0);
    const SschView v = ws.chain_sweep().sweep(t.model, ws, BodyIndex(0), 0, ws.motions(), 0);
    EXPECT_TRUE(v.points.empty());
    EXPECT_EQ(v.radius, std::numeric_limits<double>::infinity());
  }
}

}  // namespace
}  // namespace kinsweep
