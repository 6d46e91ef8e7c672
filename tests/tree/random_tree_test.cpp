// Random trees of mixed joints against brute-force forward kinematics: every sampled
// configuration of every body point lies inside the body's swept volume in every
// frame on its way to the root (eq. (7)-(8) composed along the tree).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/joints/operation_registry.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "support/containment.hpp"
#include "support/random_tree.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using namespace kinsweep::testing;

// One sampled configuration of the whole motion set (`config`, one transform per joint)
// and a point of body `fixed` there, seen from frame `frame`: an inverse motion of the
// obstacle as a lifted volume must contain it.
Vec3 sampled_obstacle_point(Rng& rng, const Model& model, const Workspace& ws, int fixed, int frame,
                            std::vector<Isometry>& config) {
  const auto joints = model.joints();
  config.assign(joints.size(), Isometry::Identity());
  for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], ws.motions()[j]);
  const Vec3 p_root = X_root(model, model.bodies()[fixed].frame, config) * sample_body_point(rng, model.bodies()[fixed].shape);
  return X_root(model, frame, config).inverse() * p_root;
}

// The exact distance of a pair's two bodies placed at one configuration (reference hulls).
double placed_distance(const Model& model, const BodyPair& pair, std::span<const Isometry> config) {
  const Ssch a = placed(model, pair.a, config), b = placed(model, pair.b, config);
  return std::max(0.0, reference_hull_distance(a.points, b.points).distance - a.radius - b.radius);
}

TEST(RandomTree, EverySampledConfigurationLiesInsideEveryVolume) {
  Rng rng(20261213);
  long samples = 0, near_boundary = 0, checks_level1 = 0, near_level1 = 0;
  double worst = -1e9;
  const int per_level = scaled(200, 20);  // samples per volume; KINSWEEP_TEST_SCALE
  for (int trial = 0; trial < 60; ++trial) {
    RandomTree t = make_tree(rng, 2 + trial % 6);
    Workspace ws(t.model, WorkspaceOptions{.volumes = VolumeSet::Every});
    const CycleResult r = run_cycle(t.model, t.state, ws);
    ASSERT_EQ(r.error, StateError::None) << describe_error(t.model, r);
    const auto joints = t.model.joints();
    for (const BodyIndex body : indices<BodyIndex>(t.model.bodies().size())) {
      const auto path = t.model.body_path(body);
      for (int level = 1; level < ws.levels(body); ++level) {
        const SschView v = ws.volume(body, level);
        for (int k = 0; k < per_level; ++k) {
          // Forward kinematics of one sampled motion from the body frame to path[level].
          std::vector<Isometry> config(joints.size(), Isometry::Identity());
          for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], ws.motions()[j]);
          const Vec3 p = forward(t.model, path, level, config, sample_body_point(rng, t.model.bodies()[body].shape));
          const double d = reference_point_hull_distance(v.points, p).distance;
          const double excess = d - v.radius;
          const double scale = 1.0 + v.radius;
          ASSERT_LE(excess, 1e-9 * scale) << "trial " << trial << " body " << body << " level " << level;
          worst = std::max(worst, excess);
          ++samples;
          if (excess > -0.02 * scale) ++near_boundary;
          if (level == 1) {
            ++checks_level1;
            if (excess > -0.01 * scale) ++near_level1;
          }
        }
      }
    }
  }
  std::printf("random trees: %ld samples, worst excess %.3e m, %.1f%% within 2%% of the boundary\n", samples,
              worst, 100.0 * near_boundary / samples);
  EXPECT_GE(samples, 400L * per_level);
  // Not vacuous: one-joint volumes are tight, so samples must reach their boundary.
  EXPECT_GT(near_level1, checks_level1 / 200);
}

// Obstacles lifted through the inverse motions of a mobile base
// (WorkspaceOptions::lift_fixed_bodies): every sampled configuration of an obstacle
// point, seen from the frame below the base, lies inside the lifted volume, and no
// sampled configuration brings a lifted pair closer than its reported distance.
TEST(RandomTree, LiftedObstaclesContainEveryInverseMotion) {
  Rng rng(20261214);
  long lifted = 0, samples = 0, near_boundary = 0, distance_checks = 0, rechecked = 0, safe_trials = 0;
  double worst = -1e9, tighter = 0, looser = 0, sum_lifted = 0, sum_forward = 0;
  const int per_pair = scaled(100, 10);  // KINSWEEP_TEST_SCALE
  for (int trial = 0; trial < 60; ++trial) {
    RandomTree t = make_tree(rng, 1 + trial % 4, true);
    // The common-frame re-check without the on-demand fill: the forward sweep's volumes.
    Workspace ws(t.model, WorkspaceOptions{.fill_on_demand = false});
    Workspace forward_ws(t.model, WorkspaceOptions{.volumes = VolumeSet::Every, .lift_fixed_bodies = false});
    const CycleResult r = run_cycle(t.model, t.state, ws);
    ASSERT_EQ(r.error, StateError::None) << describe_error(t.model, r);
    const CycleResult forward = run_cycle(t.model, t.state, forward_ws);
    // Never a stop the common-frame check would not give: where only lifted pairs stop,
    // they are checked there too.
    if (forward.verdict == Verdict::Safe) EXPECT_EQ(r.verdict, Verdict::Safe) << "trial " << trial;
    safe_trials += forward.verdict == Verdict::Safe;
    const auto joints = t.model.joints();
    const auto pairs = t.model.pairs();
    for (const PairIndex p : indices<PairIndex>(pairs.size())) {
      if (!ws.pair_lifted(p)) {
        EXPECT_EQ(ws.pairs()[p].distance.distance, forward_ws.pairs()[p].distance.distance) << "trial " << trial;
        continue;
      }
      ++lifted;
      const int frame = ws.pair_frame(p);
      const auto on_path = [&](BodyIndex body) {
        const auto path = t.model.body_path(body);
        return std::find(path.begin(), path.end(), frame) != path.end();
      };
      const bool a_fixed = !on_path(pairs[p].a);
      ASSERT_NE(a_fixed, !on_path(pairs[p].b)) << "trial " << trial << " pair " << p;
      const int fixed = a_fixed ? pairs[p].a : pairs[p].b;
      const SschView v = a_fixed ? ws.pair_volume_a(p) : ws.pair_volume_b(p);
      const double scale = 1.0 + v.radius + bounding_sphere(v).radius;
      const double reported = ws.pairs()[p].distance.lower_bound;
      sum_lifted += reported;
      sum_forward += forward_ws.pairs()[p].distance.lower_bound;
      if (reported > forward_ws.pairs()[p].distance.lower_bound + 1e-9) ++tighter;
      if (reported < forward_ws.pairs()[p].distance.lower_bound - 1e-9) ++looser;
      if (ws.pairs()[p].in_common_frame) {
        ++rechecked;
        EXPECT_EQ(ws.distance_frame(p), pairs[p].frame);
        EXPECT_EQ(reported, forward_ws.pairs()[p].distance.lower_bound) << "trial " << trial << " pair " << p;
      }
      for (int k = 0; k < per_pair; ++k) {
        std::vector<Isometry> config;
        const Vec3 p_frame = sampled_obstacle_point(rng, t.model, ws, fixed, frame, config);
        const double excess = reference_point_hull_distance(v.points, p_frame).distance - v.radius;
        ASSERT_LE(excess, 1e-9 * scale) << "trial " << trial << " pair " << p;
        worst = std::max(worst, excess);
        ++samples;
        if (excess > -0.02 * scale) ++near_boundary;
        const double exact = placed_distance(t.model, pairs[p], config);
        ASSERT_GE(exact, reported - 1e-9 * scale) << "trial " << trial << " pair " << p;
        ++distance_checks;
      }
    }
  }
  std::printf("lifted pairs: %ld, %ld samples, worst excess %.3e m, %.1f%% within 2%% of the boundary; "
              "lifted vs forward distance: %.0f tighter, %.0f looser, mean %.4f vs %.4f m; %ld stopping pairs rechecked "
              "in the common frame; %ld trials safe\n",
              lifted, samples, worst, 100.0 * near_boundary / std::max(samples, 1L), tighter, looser,
              sum_lifted / std::max(lifted, 1L), sum_forward / std::max(lifted, 1L), rechecked, safe_trials);
  EXPECT_GE(lifted, 60);
  EXPECT_GT(rechecked, 0);
  EXPECT_GT(safe_trials, 5);
  EXPECT_EQ(distance_checks, samples);
  // Not vacuous: the samples reach the lifted volumes' boundary.
  EXPECT_GT(near_boundary, samples / 100);
}

// Lifted bodies split into pieces (WorkspaceOptions::lift_piece_extent): every sampled
// inverse motion of an obstacle point lies in some lifted piece, and no sampled
// configuration brings the pair closer than the least piece distance, which the cycle
// reports for stopping pairs the pieces raise.
TEST(RandomTree, LiftedPiecesContainEveryInverseMotion) {
  Rng rng(20261221);
  long split = 0, samples = 0, near_boundary = 0, raised = 0, tighter = 0;
  double worst = -1e9;
  const int per_pair = scaled(100, 10);  // KINSWEEP_TEST_SCALE
  for (int trial = 0; trial < 60; ++trial) {
    RandomTree t = make_tree(rng, 1 + trial % 4, true);
    Workspace ws(t.model, WorkspaceOptions{.lift_piece_extent = uniform(rng, 0.1, 0.4), .lift_max_pieces = 64});
    CycleOptions all;
    all.recheck_every_lifted_pair = true;
    const CycleResult r = run_cycle(t.model, t.state, ws, all);
    ASSERT_EQ(r.error, StateError::None) << describe_error(t.model, r);
    const auto joints = t.model.joints();
    const auto pairs = t.model.pairs();
    for (const PairIndex p : indices<PairIndex>(pairs.size())) {
      if (ws.pair_pieces(p) == 0) continue;
      ++split;
      const int fixed = ws.pair_lifted_body(p), frame = ws.pair_frame(p);
      const bool lifted_a = fixed == pairs[p].a;
      const auto pieces = lifted_pieces(t.model, ws, p);
      ASSERT_EQ(static_cast<int>(pieces.size()), ws.pair_pieces(p));
      const SschView moving = lifted_a ? ws.pair_volume_b(p) : ws.pair_volume_a(p);
      double least = INFINITY;
      for (const auto& piece : pieces) least = std::min(least, ssch_distance(piece.volume, moving).lower_bound);
      const double whole = ssch_distance(ws.pair_volume_a(p), ws.pair_volume_b(p)).lower_bound;
      tighter += least > whole + 1e-9;
      const PairResult& pr = ws.pairs()[p];
      if (pr.lifted_pieces > 0) {
        ++raised;
        EXPECT_NEAR(pr.distance.lower_bound, least, 1e-9 * (1 + least)) << "trial " << trial << " pair " << p;
      }
      const double reported = pr.distance.lower_bound;
      for (int k = 0; k < per_pair; ++k) {
        std::vector<Isometry> config;
        const Vec3 p_frame = sampled_obstacle_point(rng, t.model, ws, fixed, frame, config);
        // The least excess over the pieces; exact where it is above −2 % of the scale.
        const double scale = 1.0 + bounding_sphere(pieces[0].volume).radius;
        double excess = INFINITY;
        for (const auto& piece : pieces) excess = std::min(excess, ssch_excess_banded(piece.volume, p_frame, 0.02 * scale));
        ASSERT_LE(excess, 1e-9 * scale) << "trial " << trial << " pair " << p;
        worst = std::max(worst, excess);
        ++samples;
        if (excess > -0.02 * scale) ++near_boundary;
        const double exact = placed_distance(t.model, pairs[p], config);
        ASSERT_GE(exact, std::max(least, reported) - 1e-9 * scale) << "trial " << trial << " pair " << p;
      }
    }
  }
  std::printf("lifted pieces: %ld split pairs, %ld samples, worst excess %.3e m, %.1f%% within 2%% of the boundary; "
              "pieces nearer the truth than the whole lifted body in %ld pairs, the cycle's bound raised in %ld\n",
              split, samples, worst, 100.0 * near_boundary / std::max(samples, 1L), tighter, raised);
  EXPECT_GE(split, 40);
  EXPECT_GT(tighter, 20);  // not vacuous: the pieces beat the whole lifted body
  // Samples reach the pieces' boundary (about 0.1 % within 2 %: each piece's lift adds its
  // own rounding of the arcs). The cycle's use of the pieces: LiftedPieces.* (monitor).
  EXPECT_GT(near_boundary, samples / 2000);
}

// CycleOptions::recheck_every_lifted_pair: every lifted pair at or below the safety
// distance gets the larger of its lifted and common-frame bounds, not only those checked
// until a pair confirms STOP; the verdict is the same.
TEST(RandomTree, EveryStoppingLiftedPairIsRecheckedOnRequest) {
  Rng rng(20261220);
  long stopping = 0, extra = 0, raised = 0;
  for (int trial = 0; trial < 60; ++trial) {
    RandomTree t = make_tree(rng, 1 + trial % 4, true);
    const WorkspaceOptions same{.fill_on_demand = false};  // re-checks with the forward sweep's volumes
    Workspace until(t.model, same), every(t.model, same);
    Workspace forward_ws(t.model, WorkspaceOptions{.volumes = VolumeSet::Every, .lift_fixed_bodies = false});
    CycleOptions all;
    all.recheck_every_lifted_pair = true;
    const CycleResult a = run_cycle(t.model, t.state, until);
    const CycleResult b = run_cycle(t.model, t.state, every, all);
    ASSERT_EQ(b.error, StateError::None);
    EXPECT_EQ(a.verdict, b.verdict) << "trial " << trial;
    run_cycle(t.model, t.state, forward_ws);
    const double safety = t.model.safety_distance();
    for (const PairIndex p : indices<PairIndex>(t.model.pairs().size())) {
      if (!every.pair_lifted(p)) continue;
      // The lifted bound alone: what the pair had before any recheck.
      const double lifted = ssch_distance(every.pair_volume_a(p), every.pair_volume_b(p)).lower_bound;
      if (lifted > safety) continue;
      ++stopping;
      const double reported = every.pairs()[p].distance.lower_bound;
      const double larger = std::max(lifted, forward_ws.pairs()[p].distance.lower_bound);
      if (every.pairs()[p].lifted_pieces > 0)  // the pieces raised it further
        EXPECT_GT(reported, larger) << "trial " << trial << " pair " << p;
      else
        EXPECT_NEAR(reported, larger, 1e-9) << "trial " << trial << " pair " << p;
      extra += every.pairs()[p].in_common_frame && !until.pairs()[p].in_common_frame;
      raised += reported > lifted;
    }
  }
  std::printf("stopping lifted pairs: %ld, rechecked only on request: %ld, raised by the common frame: %ld\n", stopping,
              extra, raised);
  EXPECT_GT(extra, 0);  // not vacuous: the default stops rechecking early somewhere
}

}  // namespace
}  // namespace kinsweep
