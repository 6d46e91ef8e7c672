// `kinsweep check` and `kinsweep sweep`: one monitor cycle on a STATE.json.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/io/sweep_json.hpp"

namespace kinsweep::cli {

int run_check(const ModelOptions& options, const std::string& state_path, bool json, const CycleOptions& cycle) {
  const Model model = load(options);
  const State state = load_state(state_path, model);
  // The JSON form lists every body's volume in every frame.
  Workspace ws(model, WorkspaceOptions{.volumes = json ? VolumeSet::Every : VolumeSet::Checked});
  run_cycle(model, state, ws, cycle);  // warms caches; the timed cycle below is the reported one
  const auto t0 = std::chrono::steady_clock::now();
  const CycleResult result = run_cycle(model, state, ws, cycle);
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (result.error != StateError::None) {
    std::cerr << "kinsweep: error: " << describe_error(model, result) << "\nverdict: STOP\n";
    return kInputError;
  }
  if (json) {
    std::cout << sweep_to_json(model, ws, result).dump() << "\n";
  } else {
    print_pair_table(model, ws, -1);
    std::printf("\n%zu pairs (%d exact, %d lower bounds only), safety distance %.4f m, cycle %.1f us\n",
                model.pairs().size(), result.pairs_converged, result.pairs_bounded, model.safety_distance(), us);
    std::printf("verdict: %s\n", result.verdict == Verdict::Stop ? "STOP" : "SAFE");
  }
  return result.verdict == Verdict::Stop ? kStop : kSafe;
}

}  // namespace kinsweep::cli
