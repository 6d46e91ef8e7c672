// The point cap trades tightness for time: prints the table of docs/point-reduction.md
// and checks that a larger cap never loosens the volumes on average.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"

namespace kinsweep {
namespace {

struct Row {
  double cycle_us, mean_radius, min_distance, mean_points;
};

Row measure(const Model& m, const State& s, std::size_t cap) {
  WorkspaceOptions o;
  o.max_points_per_volume = cap;
  o.volumes = VolumeSet::Every;  // the root volumes are measured
  Workspace ws(m, o);
  CycleResult r = run_cycle(m, s, ws);
  std::vector<double> t;
  for (int i = 0; i < 15; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    r = run_cycle(m, s, ws);
    t.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  double radius = 0, points = 0;
  for (const BodyIndex b : indices<BodyIndex>(m.bodies().size())) {
    const SschView v = ws.volume(b, ws.levels(b) - 1);
    radius += v.radius;
    points += static_cast<double>(v.points.size());
  }
  const double n = static_cast<double>(m.bodies().size());
  return {t[t.size() / 2], radius / n, r.min_distance, points / n};
}

void table(const char* name, const std::string& model, const std::string& state, const std::string& srdf,
           std::initializer_list<std::size_t> caps) {
  LoadOptions o;
  if (!srdf.empty()) o.srdf = srdf;
  const Model m = load_model(model, o);
  const State s = load_state(state, m);
  std::printf("%s\n| cap | cycle [us] | mean root radius [m] | mean root points | min distance [m] |\n|---|---|---|---|---|\n", name);
  double last_radius = 1e9;
  for (std::size_t cap : caps) {
    const Row r = measure(m, s, cap);
    std::printf("| %zu | %.0f | %.4f | %.1f | %.4f |\n", cap, r.cycle_us, r.mean_radius, r.mean_points, r.min_distance);
    EXPECT_LE(r.mean_radius, last_radius * 1.05) << name << " cap " << cap;
    last_radius = r.mean_radius;
  }
}

TEST(PointCap, PrintsTradeoffTable) {
  const std::string data = KINSWEEP_TEST_DATA, root = KINSWEEP_SOURCE_DIR;
  table("panda (meshes, SRDF), tests/data/panda_moving_state.json", data + "/panda/panda.urdf",
        data + "/panda_moving_state.json", data + "/panda/panda.srdf", {16, 32, 64, 128, 256});
  table("justin_like.yaml, the Fig. 8 state", root + "/models/justin_like/justin_like.yaml",
        data + "/justin_like_fig8_state.json", "", {16, 32, 64});
}

}  // namespace
}  // namespace kinsweep
