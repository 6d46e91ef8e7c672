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
#include "kinsweep/tree/workspace.hpp"
#include "support/random_tree.hpp"
#include "support/sampling.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using namespace kinsweep::testing;

// Every (body, level) of the model beyond level 0.
std::vector<FrameVolumes::Entry> every_level(const Model& m) {
  std::vector<FrameVolumes::Entry> out;
  for (int b = 0; b < static_cast<int>(m.bodies().size()); ++b)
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
    fv.update(t.model, checked);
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
    fv.update(t.model, ws);
    const auto joints = t.model.joints();
    for (int k = 0; k < static_cast<int>(fv.size()); ++k) {
      const FrameVolumes::Entry e = fv.entry(k);
      const int from = fv.from_level(k);
      if (from == e.level) continue;  // ws's own volume: the random-tree test covers it
      const SschView c = fv.coarse(ws, k);
      const BoundingSphere& cb = fv.coarse_bounds(k);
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

TEST(FrameVolumes, LevelOutsideThePathIsRefusedNamingTheBody) {
  Rng rng(7);
  const RandomTree t = make_tree(rng, 3);
  const Workspace ws(t.model);
  const std::vector<FrameVolumes::Entry> bad{{0, 99}};
  try {
    FrameVolumes fv(t.model, ws, bad);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(t.model.bodies()[0].name), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kinsweep
