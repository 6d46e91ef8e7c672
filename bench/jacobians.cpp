// Cost of the static and swept distance Jacobians (docs/jacobians.md) beside the cycle
// on the Fig. 8 model: models/justin_like/justin_like.yaml in the Fig. 8 state
// (bench/justin_like_state.json, the static Jacobians at its interval midpoints and base
// pose). Medians of the cycle alone and of the Jacobians alone, measured interleaved in
// one run, with every pair exact and with the verdict cycle (exact distances only below
// the safety distance), the Jacobians for the pairs the cycle refined. The swept
// Jacobians need positions and velocities: each joint of the Fig. 8 state starts at its
// interval's low end with the velocity whose braking reach is the interval's width.
//
//   kinsweep_jacobians [--reps N]     (run from the source tree)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "../cli/bench_stats.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include <cmath>

#include "kinsweep/monitor/distance_jacobian.hpp"
#include "kinsweep/monitor/swept_jacobian.hpp"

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

    // Swept: the Fig. 8 intervals as braking from a position and a velocity.
    State moving = state;
    for (std::size_t i = 0; i < model.inputs().size(); ++i) {
      InputState& s = moving.inputs[i];
      const Input& input = model.inputs()[i];
      if (input.kind != InputKind::OneDof || s.mode != InputState::Mode::Interval) continue;
      const double a = input.braking.deceleration / input.braking.safety_factor;
      const Interval x = s.interval;
      s = InputState{};
      s.mode = InputState::Mode::PositionVelocity;
      s.position = x.lo;
      s.velocity = std::sqrt(2.0 * a * x.width());
    }
    SweptJacobianWorkspace sjws(model, ws);
    std::printf("\nswept Jacobians (positions and velocities) of the pairs the cycle refines, those within `below`\n"
                "(CycleOptions::refine_below; the verdict cycle's is the safety distance):\n");
    std::printf("%-8s %8s %10s %10s %8s %8s %8s %8s\n", "cycle", "below m", "cycle us", "jac us", "added", "defined",
                "undef", "skipped");
    for (const double below : {model.safety_distance(), 0.1, 1e9}) {
      CycleOptions cycle;
      cycle.refine_below = below > 1.0 ? std::numeric_limits<double>::infinity() : below;  // the cycle refines them
      SweptJacobianOptions options;
      options.refine_below = below;
      CycleResult c;
      SweptJacobianResult j;
      for (int k = 0; k < 50; ++k) c = run_cycle(model, moving, ws, cycle), j = swept_distance_jacobians(model, moving, ws, sjws, options);
      std::vector<double> cycle_us, jac_us;
      for (int k = 0; k < reps; ++k) {
        cycle_us.push_back(time_us([&] { c = run_cycle(model, moving, ws, cycle); }));
        jac_us.push_back(time_us([&] { j = swept_distance_jacobians(model, moving, ws, sjws, options); }));
      }
      if (c.error != StateError::None) throw Error("the moving Fig. 8 state is invalid");
      const double mc = median(cycle_us), mj = median(jac_us);
      std::printf("%-8s %8.3g %10.1f %10.1f %7.1f%% %8d %8d %8d\n", below > 1.0 ? "exact" : "below", below, mc, mj,
                  100.0 * mj / mc, j.pairs_defined, j.pairs_undefined, j.pairs_skipped);
    }
    std::printf("\nundef: flagged (penetration, witness not unique, kink) or unsupported (a vehicle operation on\n"
                "the path: every pair of the robot with the environment); skipped: beyond `below`, or not exact.\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kinsweep_jacobians: %s\n", e.what());
    return 2;
  }
  return 0;
}
