// `kinsweep sweep --json --jacobians`: the sweep document with every refined pair's
// static distance and its gradient over the configuration (docs/jacobians.md).
// main.cpp runs `sweep` itself; this file adds the flag to that subcommand and, when the
// flag is given, runs the command at the end of parsing (the subcommand's callback),
// before main's own dispatch would.
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "common.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/collision_matrix.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/io/sweep_json.hpp"
#include "kinsweep/monitor/distance_jacobian.hpp"
#include "registry.hpp"

namespace kinsweep::cli {
namespace {

bool jacobians = false;

int run_sweep_jacobians(const CLI::App& sweep) {
  // The options main bound for `sweep`, bound again to this run's variables: each given
  // option's results are replayed into its twin, so defaults and conversions stay main's.
  CLI::App twin;
  ModelOptions options;
  std::string state_path;
  CycleOptions cycle;
  add_model_options(twin, options);
  twin.add_option("--state", state_path);
  add_cycle_options(twin, cycle);
  for (CLI::Option* o : twin.get_options()) {
    const CLI::Option* given = sweep.get_option_no_throw(o->get_name());
    if (!given || given->count() == 0) continue;
    o->add_result(given->results());
    o->run_callback();
  }
  for (const CLI::Option* o : sweep.get_options()) {
    const std::string name = o->get_name();
    if (o->count() > 0 && !twin.get_option_no_throw(name) && name != "--json" && name != "--jacobians")
      throw Error("--jacobians checks the model's own pairs; not with " + name);
  }
  require(sweep.get_option("--json")->count() > 0, "--jacobians: the gradients are in the JSON form only; add --json");

  const Model model = load(options);
  const State state = load_state(state_path, model);
  if (options.srdf.empty() && options.model.ends_with(".urdf"))
    if (const std::string w = self_overlap_warning(model, state); !w.empty()) std::cerr << "kinsweep: warning: " << w << "\n";
  Workspace ws(model, WorkspaceOptions{.volumes = VolumeSet::Every});
  run_cycle(model, state, ws, cycle);  // warms the caches as plain `sweep` does: the same document
  const CycleResult result = run_cycle(model, state, ws, cycle);
  if (result.error != StateError::None) {
    std::cerr << "kinsweep: error: " << describe_error(model, result) << "\nverdict: STOP\n";
    return kInputError;
  }
  JacobianWorkspace jws(model);
  JacobianOptions jacobian_options;
  jacobian_options.refined_in = &ws;  // the pairs this cycle refined
  const JacobianResult jr = distance_jacobians(model, state, jws, jacobian_options);
  if (jr.error != StateError::None) {
    std::cerr << "kinsweep: error: " << describe_error(model, jr) << "\nverdict: STOP\n";
    return kInputError;
  }
  nlohmann::json doc = sweep_to_json(model, ws, result);
  add_jacobians_to_json(doc, model, jws);
  std::cout << doc.dump() << "\n";
  return result.verdict == Verdict::Stop ? kStop : kSafe;
}

const RegisterCommand registration{[](CLI::App& app) -> std::pair<CLI::App*, CommandRunner> {
  CLI::App* sweep = app.get_subcommand("sweep");
  sweep->add_flag("--jacobians", jacobians,
                  "With --json: every refined pair's static distance and its gradient over the joints (docs/jacobians.md)");
  sweep->callback([sweep] {
    if (!jacobians) return;
    int code = kInputError;
    try {
      code = run_sweep_jacobians(*sweep);
    } catch (const std::exception& e) {
      std::cerr << "kinsweep: error: " << e.what() << "\nverdict: STOP\n";
    }
    std::cout.flush();
    std::exit(code);  // main would run the plain sweep next
  });
  // main dispatches `sweep` before the registered commands: this runner is never reached.
  return {sweep, [] { return static_cast<int>(kFailure); }};
}};

}  // namespace
}  // namespace kinsweep::cli
