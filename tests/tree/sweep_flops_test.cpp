// Workspace::count_flops: the sweep sums the flops of the calls it makes, and counting
// changes neither the volumes nor, with the counter cleared, the cycle.
#include <gtest/gtest.h>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/monitor.hpp"

namespace kinsweep {
namespace {

TEST(SweepFlops, CountsTheRealSweepAndLeavesItUnchanged) {
  const std::string root = KINSWEEP_SOURCE_DIR;
  const Model m = load_model(root + "/models/justin_like/justin_like.yaml");
  const State s = load_state(root + "/bench/justin_like_state.json", m);
  Workspace plain(m), counted(m);
  run_cycle(m, s, plain);
  run_cycle(m, s, counted);
  SweepFlops f, g;
  counted.count_flops(&f);
  sweep(m, counted);
  counted.count_flops(&g);
  sweep(m, counted);
  counted.count_flops(nullptr);
  sweep(m, counted);  // no counter: nothing more is added
  EXPECT_TRUE(f.known) << f.unknown_operation;
  EXPECT_GT(f.operations, 0.0);
  EXPECT_GT(f.reductions, 0.0);
  EXPECT_GT(f.bounds, 0.0);
  EXPECT_GT(f.reduced_volumes, 0u);
  EXPECT_GT(f.volumes, f.reduced_volumes);
  EXPECT_EQ(f.radii, 2.0 * static_cast<double>(f.volumes));
  // Deterministic: the same motions give the same count.
  EXPECT_EQ(f.total(), g.total());
  EXPECT_EQ(f.points_out, g.points_out);
  // The volumes are those of the workspace that never counted.
  for (const PairIndex p : indices<PairIndex>(m.pairs().size())) {
    const SschView a = plain.pair_volume_a(p), b = counted.pair_volume_a(p);
    ASSERT_EQ(a.points.size(), b.points.size());
    EXPECT_EQ(a.radius, b.radius);
    for (std::size_t k = 0; k < a.points.size(); ++k) EXPECT_EQ(a.points[k], b.points[k]);
  }
}

}  // namespace
}  // namespace kinsweep
