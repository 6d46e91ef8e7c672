// Cost of the static distance Jacobians (docs/jacobians.md) beside the cycle on the
// Fig. 8 model: models/justin_like/justin_like.yaml in the Fig. 8 state
// (bench/justin_like_state.json, the Jacobians at its interval midpoints and base pose).
// Medians of the cycle alone and of the Jacobians alone, measured interleaved in one
// run, with every pair exact and with the verdict cycle (exact distances only below
// the safety distance), the Jacobians for the pairs the cycle refined.
//
//   kinsweep_jacobians [--reps N]     (run from the source tree)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../cli/bench_stats.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/monitor/distance_jacobian.hpp"

using namespace kinsweep;

namespace {

using cli::bench_stats::Clock;
using cli::bench_stats::median;

template <class F>
double time_us(F&& f) {
  const auto t0 = Clock::now();
  f();
  return cli::bench_stats::us_between(t0, Clock::now());
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 2000;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--reps" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
  try {
    const Model model = load_model("models/justin_like/justin_like.yaml");
    const State state = load_state("bench/justin_like_state.json", model);
    Workspace ws(model);
    JacobianWorkspace jws(model);
    std::printf("justin_like: %zu pairs, %zu coordinates, safety distance %.3f m; %d reps, medians in us\n\n",
                model.pairs().size(), jws.coordinates(), model.safety_distance(), reps);
    std::printf("%-8s %10s %10s %8s %8s %8s %8s\n", "cycle", "cycle us", "jac us", "added", "exact", "defined", "undef");
    for (const bool verdict : {false, true}) {
      CycleOptions cycle;
      JacobianOptions jacobian;
      if (verdict) cycle.refine_below = model.safety_distance();
      jacobian.refined_in = &ws;  // the pairs this cycle refined
      CycleResult c;
      JacobianResult j;
      for (int k = 0; k < 50; ++k) c = run_cycle(model, state, ws, cycle), j = distance_jacobians(model, state, jws, jacobian);
      std::vector<double> cycle_us, jac_us;
      for (int k = 0; k < reps; ++k) {
        cycle_us.push_back(time_us([&] { c = run_cycle(model, state, ws, cycle); }));
        jac_us.push_back(time_us([&] { j = distance_jacobians(model, state, jws, jacobian); }));
      }
      if (c.error != StateError::None || j.error != StateError::None) throw Error("the Fig. 8 state is invalid");
      const double mc = median(cycle_us), mj = median(jac_us);
      std::printf("%-8s %10.1f %10.1f %7.1f%% %8d %8d %8d\n", verdict ? "verdict" : "exact", mc, mj, 100.0 * mj / mc,
                  c.pairs_converged, j.pairs_defined, j.pairs_undefined);
    }
    std::printf("\nadded = Jacobians / cycle; exact = pairs the cycle refined; defined / undef = pairs with a\n"
                "gradient / flagged (penetration, witness not unique); the rest were not computed.\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinsweep_jacobians: %s\n", e.what());
    return 2;
  }
  return 0;
}
