// Scene meshes of the Panda: swept volumes lie on the monitor's root-frame volumes, the bodies
// at the state's configuration lie inside them, and colours follow the documented ramp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/viz/scene.hpp"

namespace kinsweep::viz {
namespace {

TEST(DistanceColour, RampFromRedThroughYellowToGreen) {
  const DistanceColours c{.span = 0.2, .alpha = 0.4f};
  const auto at = [&](double d) { return distance_colour(d, 0.05, c); };
  EXPECT_EQ(at(0.0), (std::array<float, 4>{1, 0, 0, 0.4f}));
  EXPECT_EQ(at(0.05), (std::array<float, 4>{1, 0, 0, 0.4f}));
  EXPECT_EQ(at(0.15), (std::array<float, 4>{1, 1, 0, 0.4f}));
  EXPECT_EQ(at(0.25), (std::array<float, 4>{0, 1, 0, 0.4f}));
  EXPECT_EQ(at(std::numeric_limits<double>::infinity()), (std::array<float, 4>{0, 1, 0, 0.4f}));
  EXPECT_EQ(at(std::nan("")), (std::array<float, 4>{1, 0, 0, 0.4f}));
  const auto mid = at(0.1);  // a quarter of the way: orange
  EXPECT_FLOAT_EQ(mid[0], 1.0f);
  EXPECT_FLOAT_EQ(mid[1], 0.5f);
}

struct Panda {
  Model model;
  State state;
};

Panda panda() {
  const std::string data = KINSWEEP_TEST_DATA;
  LoadOptions options;
  options.srdf = data + "/panda/panda.srdf";
  Model model = load_model(data + "/panda/panda.urdf", options);
  State state = load_state(data + "/panda_moving_state.json", model);
  return {std::move(model), std::move(state)};
}

double point_distance(const Vec3& x, SschView volume) {
  return ssch_distance(SschView{std::span<const Vec3>(&x, 1), 0.0}, volume).distance;
}

TEST(Scene, SweptVolumesAndBodiesOfThePanda) {
  const Panda p = panda();
  Workspace ws(p.model, WorkspaceOptions{.volumes = VolumeSet::Every});
  const CycleResult cycle = run_cycle(p.model, p.state, ws);
  ASSERT_EQ(cycle.error, StateError::None);
  const TessellationOptions tessellation{12};
  const std::vector<NamedMesh> swept = swept_volume_meshes(p.model, ws, tessellation);
  const std::vector<NamedMesh> bodies = body_meshes(p.model, p.state, tessellation);
  const auto model_bodies = p.model.bodies();
  ASSERT_EQ(swept.size(), model_bodies.size());
  ASSERT_EQ(bodies.size(), model_bodies.size());

  const std::vector<double> nearest = nearest_distances(p.model, ws);
  int coloured_pairs = 0;
  long inside = 0;
  for (std::size_t b = 0; b < model_bodies.size(); ++b) {
    const BodyIndex body(static_cast<int>(b));
    const SschView volume = ws.volume(body, ws.levels(body) - 1);
    EXPECT_EQ(swept[b].name, model_bodies[b].name);
    EXPECT_EQ(bodies[b].name, model_bodies[b].name);
    ASSERT_FALSE(swept[b].mesh.triangles.empty()) << swept[b].name;
    const double tol = tessellation_tolerance(volume.radius, tessellation);
    for (const Vec3& v : swept[b].mesh.vertices) {  // on the monitor's root-frame volume
      const double d = ssch_distance(SschView{std::span<const Vec3>(&v, 1), 0.0}, SschView{volume.points, 0.0}).core_distance;
      ASSERT_LE(d, volume.radius + 1e-9) << swept[b].name;
      ASSERT_GE(d, volume.radius - tol - 1e-9) << swept[b].name;
    }
    // The body at the state's position is one configuration of the braking motion.
    for (const Vec3& v : bodies[b].mesh.vertices) {
      ASSERT_LE(point_distance(v, volume), 1e-9) << bodies[b].name;
      ++inside;
    }
    EXPECT_EQ(swept[b].rgba, distance_colour(nearest[b], p.model.safety_distance()));
    EXPECT_FLOAT_EQ(swept[b].rgba[3], 0.4f);
    EXPECT_FLOAT_EQ(bodies[b].rgba[3], 1.0f);
    // Distances at one configuration are at least those of the whole motion: never redder.
    EXPECT_GE(bodies[b].rgba[1], swept[b].rgba[1] - 1e-6f) << bodies[b].name;
    EXPECT_LE(bodies[b].rgba[0], swept[b].rgba[0] + 1e-6f) << bodies[b].name;
    if (std::isfinite(nearest[b])) ++coloured_pairs;
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(coloured_pairs, 5);
}

TEST(Scene, BodyMeshesRejectAStateOfTheWrongSize) {
  const Panda p = panda();
  State wrong = p.state;
  wrong.inputs.pop_back();
  EXPECT_THROW(body_meshes(p.model, wrong), Error);
}

}  // namespace
}  // namespace kinsweep::viz
