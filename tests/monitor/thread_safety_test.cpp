// Thread safety (docs/thread-safety.md): one const Model shared by many threads, each
// with its own Workspace, and BatchCheckers working at the same time. Every thread's
// results must equal, bit for bit, those of one thread alone. Run under TSan by
// scripts/hardening, which proves the absence of data races on these paths.
#include <gtest/gtest.h>

#include <cstring>
#include <thread>
#include <vector>

#include "kinsweep/io/load_model.hpp"
#include "kinsweep/monitor/batch.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "support/random_state.hpp"
#include "support/scale.hpp"

namespace kinsweep {
namespace {

using namespace kinsweep::testing;

bool same(const CycleResult& a, const CycleResult& b) {
  return a.verdict == b.verdict && a.error == b.error && a.closest_pair == b.closest_pair &&
         std::memcmp(&a.min_distance, &b.min_distance, sizeof(double)) == 0;
}

std::vector<State> states(const Model& model, int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<State> out;
  for (int i = 0; i < n; ++i) out.push_back(random_state(rng, model));
  return out;
}

// Cycles on a fresh workspace, one state after the other (warm starts carried along).
std::vector<CycleResult> run_all(const Model& model, const std::vector<State>& s) {
  Workspace ws(model);
  std::vector<CycleResult> out;
  for (const State& x : s) out.push_back(run_cycle(model, x, ws));
  return out;
}

TEST(ThreadSafety, SharedModelOwnWorkspacesAndBatchCheckersConcurrently) {
  const Model model = load_model(std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml");
  constexpr int kMonitors = 3;
  const int n = scaled(300, 20);
  std::vector<std::vector<State>> work;
  std::vector<std::vector<CycleResult>> expected;
  for (int t = 0; t < kMonitors; ++t) {
    work.push_back(states(model, n, 100 + t));
    expected.push_back(run_all(model, work.back()));
  }
  const std::vector<State> batch = states(model, n, 200);
  // Batch items start cold: compare with a fresh workspace per state.
  std::vector<CycleResult> batch_cold;
  for (const State& x : batch) {
    Workspace ws(model);
    batch_cold.push_back(run_cycle(model, x, ws));
  }
  std::vector<std::vector<double>> path;
  for (int k = 0; k < 8; ++k) path.push_back(std::vector<double>(configuration_size(model), 0.05 * k));

  std::vector<std::vector<CycleResult>> got(kMonitors);
  std::vector<CycleResult> batch_got_a, batch_got_b, path_a, path_b;
  BatchChecker shared_checker(model, 2);
  {
    std::vector<std::thread> threads;
    for (int t = 0; t < kMonitors; ++t)
      threads.emplace_back([&, t] { got[t] = run_all(model, work[t]); });
    // Two planners calling one checker: their calls are serialised by the checker.
    threads.emplace_back([&] { batch_got_a = shared_checker.check(batch); });
    threads.emplace_back([&] { path_a = shared_checker.check_path(path); });
    // A planner with a checker of its own, and read-only queries of the model.
    threads.emplace_back([&] {
      BatchChecker own(model, 2);
      batch_got_b = own.check(batch);
      path_b = own.check_path(path);
      for (const Input& input : model.inputs()) EXPECT_GE(model.find_input(input.name), 0);
    });
    for (std::thread& th : threads) th.join();
  }
  for (int t = 0; t < kMonitors; ++t) {
    ASSERT_EQ(got[t].size(), expected[t].size());
    for (std::size_t i = 0; i < got[t].size(); ++i) ASSERT_TRUE(same(got[t][i], expected[t][i])) << t << " " << i;
  }
  ASSERT_EQ(batch_got_a.size(), batch.size());
  for (std::size_t i = 0; i < batch.size(); ++i) {
    EXPECT_TRUE(same(batch_got_a[i], batch_cold[i])) << i;
    EXPECT_TRUE(same(batch_got_b[i], batch_cold[i])) << i;
  }
  ASSERT_EQ(path_a.size(), path.size() - 1);
  for (std::size_t i = 0; i < path_a.size(); ++i) EXPECT_TRUE(same(path_a[i], path_b[i])) << i;
}

}  // namespace
}  // namespace kinsweep
