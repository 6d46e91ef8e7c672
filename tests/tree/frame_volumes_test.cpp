// Check-frame volumes swept on demand (FrameVolumes): the full volume is the one sweep()
// computes, bit for bit, and the coarse one (a ball swept through the remaining joints)
// contains every sampled configuration of the body and of that ball.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <vector>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/reference_distance.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/tree/frame_volumes.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/monitor/workspace.hpp"
#include "support/random_tree.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using namespace kinsweep::testing;

// Every (body, level) of the model beyond level 0.
std::vector<FrameVolumes::Entry> every_level(const Model& m) {
  std::vector<FrameVolumes::Entry> out;
  for (const BodyIndex b : indices<BodyIndex>(m.bodies().size()))
    for (int l = 1; l < static_cast<int>(m.body_path(b).size()); ++l) out.push_back({b, l});
  return out;
}

TEST(FrameVolumes, FullIsTheSweptVolumeBitForBit) {
  Rng rng(20261216);
  int compared = 0, on_demand = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const RandomTree t = make_tree(rng, 2 + trial % 6, trial % 2 == 1);
    Workspace checked(t.model), every(t.model, WorkspaceOptions{.volumes = VolumeSet::Every});
    const auto entries = every_level(t.model);
    FrameVolumes fv(t.model, checked, entries);
    ASSERT_EQ(run_cycle(t.model, t.state, checked).error, StateError::None);
    ASSERT_EQ(run_cycle(t.model, t.state, every).error, StateError::None);
    fv.update();
    for (int k = 0; k < static_cast<int>(fv.size()); ++k) {
      const FrameVolumes::Entry e = fv.entry(k);
      const SschView a = fv.full(t.model, checked, k), b = every.volume(e.body, e.level);
      ASSERT_EQ(a.points.size(), b.points.size()) << "trial " << trial << " entry " << k;
      ASSERT_TRUE(std::equal(a.points.begin(), a.points.end(), b.points.begin())) << "trial " << trial << " entry " << k;
      ASSERT_EQ(a.radius, b.radius) << "trial " << trial << " entry " << k;
      ++compared;
      on_demand += fv.from_level(k) != e.level;
      // Swept once per update: a second call returns the same view.
      EXPECT_EQ(fv.full(t.model, checked, k).points.data(), a.points.data());
    }
  }
  EXPECT_GT(on_demand, compared / 3);  // most entries are below what the pairs need
}

TEST(FrameVolumes, CoarseContainsEverySampledConfiguration) {
  Rng rng(20261217);
  const int per_entry = scaled(24, 6);  // KINSWEEP_TEST_SCALE
  long body_samples = 0, ball_samples = 0, near = 0;
  double worst = -1e9;
  for (int trial = 0; trial < 30; ++trial) {
    const RandomTree t = make_tree(rng, 2 + trial % 6, trial % 2 == 1);
    Workspace ws(t.model);
    const auto entries = every_level(t.model);
    FrameVolumes fv(t.model, ws, entries);
    ASSERT_EQ(run_cycle(t.model, t.state, ws).error, StateError::None);
    fv.update();
    const auto joints = t.model.joints();
    for (int k = 0; k < static_cast<int>(fv.size()); ++k) {
      const FrameVolumes::Entry e = fv.entry(k);
      const int from = fv.from_level(k);
      if (from == e.level) continue;  // ws's own volume: the random-tree test covers it
      const SschView c = fv.coarse(t.model, ws, k);
      const BoundingSphere cb = fv.coarse_bounds(t.model, ws, k);
      const auto path = t.model.body_path(e.body);
      const BoundingSphere ball = bounding_sphere(ws.volume(e.body, from));
      const double scale = 1.0 + c.radius;
      const auto inside = [&](const Vec3& p, const char* what) {
        // The nearest vertex bounds the hull distance from above: well inside by it, the
        // excess is at most that bound (far from the boundary); else the exact distance.
        double vertex = std::numeric_limits<double>::infinity();
        for (const Vec3& x : c.points) vertex = std::min(vertex, (p - x).norm());
        const double excess = vertex - c.radius <= -0.02 * scale
                                  ? vertex - c.radius
                                  : reference_point_hull_distance(c.points, p).distance - c.radius;
        EXPECT_LE(excess, 1e-9 * scale) << what << ", trial " << trial << " entry " << k;
        EXPECT_LE((p - cb.center).norm(), cb.radius * (1 + 1e-12) + 1e-12) << "bounds, trial " << trial;
        return excess;
      };
      for (int i = 0; i < per_entry; ++i) {
        std::vector<Isometry> config(joints.size(), Isometry::Identity());
        for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], ws.motions()[j]);
        // The body itself, from its frame down to the target frame.
        inside(forward(t.model, path, e.level, config, sample_body_point(rng, t.model.bodies()[static_cast<std::size_t>(e.body)].shape)),
               "body point");
        ++body_samples;
        // The ball's surface, from the level it starts at: the set the coarse volume bounds.
        const Vec3 q = ball.center + ball.radius * random_unit(rng);
        const double excess = inside(forward(t.model, path.subspan(static_cast<std::size_t>(from)), e.level - from, config, q), "ball point");
        worst = std::max(worst, excess);
        ++ball_samples;
        if (excess > -0.02 * scale) ++near;
      }
    }
  }
  std::printf("coarse check-frame volumes: %ld body and %ld ball samples, worst excess %.3e m, %.1f%% near the boundary\n",
              body_samples, ball_samples, worst, 100.0 * near / std::max(1L, ball_samples));
  EXPECT_GE(ball_samples, 100L * per_entry);
  EXPECT_GT(near, ball_samples / 100);  // not vacuous: the ball's sweep reaches the boundary
}

// A cluster's coarse volume contains every sampled configuration of each member body, and
// of the ball it sweeps (which reaches its boundary). Clusters only join entries with the
// same tag and the same joints left to sweep.
TEST(FrameVolumes, ClusterCoarseContainsEveryMembersSampledConfigurations) {
  Rng rng(20261220);
  const int per_member = scaled(12, 4);  // KINSWEEP_TEST_SCALE
  long body_samples = 0, ball_samples = 0, near = 0, clusters = 0, nested = 0;
  double worst = -1e9;
  for (int trial = 0; trial < 40; ++trial) {
    const RandomTree t = make_tree(rng, 3 + trial % 6, trial % 2 == 1);
    Workspace ws(t.model);
    std::vector<FrameVolumes::Entry> entries;
    for (const BodyIndex b : indices<BodyIndex>(t.model.bodies().size())) {
      const int root = static_cast<int>(t.model.body_path(b).size()) - 1;
      entries.push_back({b, root, 0});
      entries.push_back({b, root, 1});  // another tag: never in the same cluster as the first
    }
    FrameVolumes fv(t.model, ws, entries);
    ASSERT_EQ(run_cycle(t.model, t.state, ws).error, StateError::None);
    fv.update();
    const auto joints = t.model.joints();
    const auto members = fv.members();
    for (int c = 0; c < static_cast<int>(fv.clusters().size()); ++c) {
      const FrameVolumes::Cluster& cl = fv.clusters()[static_cast<std::size_t>(c)];
      ++clusters;
      nested += !cl.root;
      ASSERT_GE(cl.count, 2);
      const SschView v = fv.cluster_coarse(t.model, ws, c);
      ASSERT_FALSE(v.points.empty());
      const BoundingSphere ball = fv.cluster_ball(c);
      const double scale = 1.0 + v.radius;
      const auto excess = [&](const Vec3& p) {
        double vertex = std::numeric_limits<double>::infinity();
        for (const Vec3& x : v.points) vertex = std::min(vertex, (p - x).norm());
        return vertex - v.radius <= -0.02 * scale ? vertex - v.radius
                                                  : reference_point_hull_distance(v.points, p).distance - v.radius;
      };
      const FrameVolumes::Entry first = fv.entry(members[static_cast<std::size_t>(cl.first)]);
      for (int i = cl.first; i < cl.first + cl.count; ++i) {
        const int k = members[static_cast<std::size_t>(i)];
        const FrameVolumes::Entry e = fv.entry(k);
        EXPECT_EQ(e.tag, first.tag);
        const auto path = t.model.body_path(e.body);
        const int from = fv.from_level(k);
        // The member's ball lies inside the cluster's.
        const BoundingSphere own = bounding_sphere(ws.volume(e.body, from));
        EXPECT_LE((own.center - ball.center).norm() + own.radius, ball.radius * (1 + 1e-12) + 1e-12);
        for (int s = 0; s < per_member; ++s) {
          std::vector<Isometry> config(joints.size(), Isometry::Identity());
          for (std::size_t j = 0; j < joints.size(); ++j) config[j] = sample_joint(rng, joints[j], ws.motions()[j]);
          const Vec3 p = forward(t.model, path, e.level, config,
                                 sample_body_point(rng, t.model.bodies()[static_cast<std::size_t>(e.body)].shape));
          EXPECT_LE(excess(p), 1e-9 * scale) << "body point, trial " << trial << " cluster " << c;
          ++body_samples;
          const Vec3 q = ball.center + ball.radius * random_unit(rng);
          const double x = excess(forward(t.model, path.subspan(static_cast<std::size_t>(from)), e.level - from, config, q));
          EXPECT_LE(x, 1e-9 * scale) << "ball point, trial " << trial << " cluster " << c;
          worst = std::max(worst, x);
          ++ball_samples;
          if (x > -0.02 * scale) ++near;
        }
      }
    }
  }
  std::printf("cluster volumes: %ld clusters (%ld nested), %ld body and %ld ball samples, worst excess %.3e m, "
              "%.1f%% near the boundary\n",
              clusters, nested, body_samples, ball_samples, worst, 100.0 * near / std::max(1L, ball_samples));
  EXPECT_GT(clusters, 40);
  EXPECT_GT(nested, 0);
  EXPECT_GT(near, ball_samples / 100);  // not vacuous
}

TEST(FrameVolumes, LevelOutsideThePathIsRefusedNamingTheBody) {
  Rng rng(7);
  const RandomTree t = make_tree(rng, 3);
  const Workspace ws(t.model);
  const std::vector<FrameVolumes::Entry> bad{{BodyIndex(0), 99}};
  try {
    FrameVolumes fv(t.model, ws, bad);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(t.model.bodies()[0].name), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kinsweep
