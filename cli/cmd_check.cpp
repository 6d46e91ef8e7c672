// `kinsweep check` and `kinsweep sweep`: one monitor cycle on a STATE.json, with a sensed
// cloud when --cloud or --depth is given (docs/sensed-world.md), and for sweep --json the
// distance gradients on request (--jacobians, docs/jacobians.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <string>

#include "common.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/collision_matrix.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/io/sweep_json.hpp"
#include "kinsweep/monitor/distance_jacobian.hpp"
#include "registry.hpp"
#ifdef KINSWEEP_CLI_CLOUD
#include "cloud_options.hpp"
#include "kinsweep/io/tracked_file.hpp"
#include "kinsweep/monitor/tracked_world.hpp"
#endif

namespace kinsweep::cli {

namespace {

#ifdef KINSWEEP_CLI_CLOUD
// The nearest cloud pairs, nearest first, at most `limit` rows.
void print_cloud_table(const Model& model, const SensedWorkspace& sws, std::size_t limit) {
  const auto pairs = sws.pairs();
  std::vector<std::size_t> order(pairs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return pairs[x].distance.distance < pairs[y].distance.distance; });
  std::printf("%4s  %-22s %-22s %-20s %12s  %s\n", "#", "body", "cloud", "frame", "distance [m]", "");
  for (std::size_t r = 0; r < std::min(limit, order.size()); ++r) {
    const SensedPair& p = pairs[order[r]];
    const double d = p.distance.distance;
    std::printf("%4zu  %-22s %-22s %-20s %12.6f  %s\n", r + 1, model.body(p.body).name.c_str(),
                "(cloud)", model.frame(p.frame).name.c_str(), d,
                !(d > model.safety_distance()) ? "<= safety distance" : !p.distance.exact ? "(lower bound)" : "");
  }
}
#endif

}  // namespace

void add_speed_scale_options(CLI::App& app, bool& enabled, SpeedScalingOptions& options) {
  app.add_flag("--speed-scale", enabled,
               "Also find the largest certified fraction of the state's velocities (docs/speed-scaling.md)");
  app.add_option("--speed-scale-cycles", options.max_cycles, "Most cycles the speed-scale search evaluates")
      ->default_val(options.max_cycles)
      ->check(CLI::PositiveNumber);
  app.add_option("--speed-scale-tolerance", options.tolerance, "The speed-scale search stops within this of the edge")
      ->default_val(options.tolerance);
  app.add_option("--speed-scale-budget-us", options.budget_us, "Wall-clock budget of the speed-scale search [us]; 0: none")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("!--speed-scale-full-cycles", options.ramp,
               "Judge every fraction by a full cycle instead of the ramp's pair checks (docs/speed-scaling.md#the-ramp)");
}

int run_check(const ModelOptions& options, const std::string& state_path, bool json, const CycleOptions& cycle,
              const CloudOptions* cloud_options, const SpeedScalingOptions* scaling, bool jacobians) {
  require(!jacobians || json, "--jacobians: the gradients are in the JSON form only; add --json");
  require(!jacobians || !scaling, "--jacobians checks the model's own pairs; not with --speed-scale");
#ifdef KINSWEEP_CLI_CLOUD
  require(!jacobians || !cloud_options || (!cloud_options->given() && cloud_options->tracked.empty()),
          "--jacobians checks the model's own pairs; not with --cloud, --depth or --tracked");
#endif
  const Model model = load(options);
  const State state = load_state(state_path, model);
  // A bare URDF checks every non-adjacent pair; overlapping ones would stop every cycle.
  if (options.srdf.empty() && options.model.ends_with(".urdf"))
    if (const std::string w = self_overlap_warning(model, state); !w.empty()) std::cerr << "kinsweep: warning: " << w << "\n";
  // The JSON form lists every body's volume in every frame.
  WorkspaceOptions ws_options{.volumes = json ? VolumeSet::Every : VolumeSet::Checked};
#ifdef KINSWEEP_CLI_CLOUD
  std::optional<LoadedCloud> cloud;
  if (cloud_options && cloud_options->given()) {
    cloud = load_cloud(model, state, *cloud_options);  // errors name the file: exit 2, STOP
  }
  // Tracked objects, published as captured at time 0 and checked at their file's age.
  std::optional<TrackedWorld> tracked;
  TrackedFile tracked_file;
  if (cloud_options && !cloud_options->tracked.empty()) {
    tracked_file = load_tracked_file(cloud_options->tracked);  // errors name the file: exit 2, STOP
    TrackerSpec spec;
    spec.name = cloud_options->tracked;
    spec.max_objects = std::max<std::size_t>(1, tracked_file.objects.size());
    for (const TrackedObject& o : tracked_file.objects) spec.max_points = std::max(spec.max_points, o.shape.points.size());
    tracked.emplace(model, spec);
    tracked->publish(tracked_file.objects, 0.0);
  }
#else
  (void)cloud_options;
#endif
  Workspace ws(model, ws_options);
#ifdef KINSWEEP_CLI_CLOUD
  std::optional<SensedWorkspace> sws;
  if (cloud) sws.emplace(*cloud->world, ws);
  std::optional<TrackedWorkspace> tws;
  if (tracked) tws.emplace(*tracked, ws);
  SensedOptions tracked_options;
  tracked_options.now = tracked_file.age;
  if (cloud_options) tracked_options.horizon = cloud_options->horizon;
  const auto cycle_once = [&] {
    CycleResult r = cloud ? run_cycle(model, state, ws, *cloud->world, *sws, cycle, cloud->sensed)
                          : run_cycle(model, state, ws, cycle);
    if (tracked && r.error == StateError::None &&
        update_tracked(model, state, ws, *tracked, *tws, tracked_options).verdict == Verdict::Stop)
      r.verdict = Verdict::Stop;
    return r;
  };
#else
  const auto cycle_once = [&] { return run_cycle(model, state, ws, cycle); };
#endif
  // The speed-scaling query first: the cycles below then leave the full cycle's volumes in ws.
  std::optional<SpeedScalingResult> scaled;
  double scaled_us = 0.0;
  if (scaling) {
#ifdef KINSWEEP_CLI_CLOUD
    if (cloud || tracked) throw Error("--speed-scale checks the model's own pairs; not with --cloud, --depth or --tracked");
#endif
    SpeedScalingOptions o = *scaling;
    o.cycle = cycle;
    SpeedScalingWorkspace sws(model);
    speed_scale(model, state, ws, sws, o);  // warms caches, as for the cycle below
    sws.reset();                            // the reported query searches cold
    const auto t0 = std::chrono::steady_clock::now();
    scaled = speed_scale(model, state, ws, sws, o);
    scaled_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }
  cycle_once();  // warms caches; the timed cycle below is the reported one
  const auto t0 = std::chrono::steady_clock::now();
  const CycleResult result = cycle_once();
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  if (result.error != StateError::None) {
    std::cerr << "kinsweep: error: " << describe_error(model, result) << "\nverdict: STOP\n";
    return kInputError;
  }
#ifdef KINSWEEP_CLI_CLOUD
  // A sensed error of the command line's making (no --horizon for intervals): an input error.
  if (cloud && sws->result().error != SensedError::None) {
    std::cerr << "kinsweep: error: " << cloud->file << ": " << describe_error(model, *cloud->world, sws->result())
              << "\nverdict: STOP\n";
    return kInputError;
  }
  if (tracked && tws->result().error != SensedError::None) {
    std::cerr << "kinsweep: error: " << cloud_options->tracked << ": "
              << (tws->result().error == SensedError::NoStopTime
                      ? "moving objects need --horizon for joints given as intervals (input '" +
                            model.input(tws->result().error_input).name + "')"
                      : std::string("the tracked objects cannot be checked"))
              << "\nverdict: STOP\n";
    return kInputError;
  }
#endif
  if (json) {
    nlohmann::json doc = sweep_to_json(model, ws, result);
#ifdef KINSWEEP_CLI_CLOUD
    if (cloud) {
      doc["environment"] = environment_to_json(model, *cloud->world, *sws);
      doc["environment"]["file"] = cloud->file;
      doc["environment"]["age"] = cloud_options->cloud_age;
    }
    if (tracked) {
      nlohmann::json pairs = nlohmann::json::array();
      for (const TrackedPair& p : tws->pairs())
        pairs.push_back({{"object", tracked_file.objects[static_cast<std::size_t>(p.object)].name},
                         {"body", model.body(p.body).name},
                         {"frame", model.frames()[0].name},
                         {"distance", p.distance.distance},
                         {"lower_bound_only", !is_exact(p.distance.status)}});
      doc["tracked"] = {{"file", cloud_options->tracked}, {"age", tracked_file.age},
                        {"stop_time", tws->result().stop_time}, {"min_distance", tws->result().min_distance},
                        {"pairs", pairs}};
    }
#endif
    if (jacobians) {
      JacobianWorkspace jws(model);
      JacobianOptions jo;
      jo.refined_in = &ws;  // the pairs this cycle refined
      const JacobianResult jr = distance_jacobians(model, state, jws, jo);
      if (jr.error != StateError::None) {
        std::cerr << "kinsweep: error: " << describe_error(model, jr) << "\nverdict: STOP\n";
        return kInputError;
      }
      add_jacobians_to_json(doc, model, jws);
      SweptJacobianWorkspace sjws(model, ws);
      if (const SweptJacobianResult sr = swept_distance_jacobians(model, state, ws, sjws); sr.error != StateError::None) {
        std::cerr << "kinsweep: error: " << describe_error(model, sr) << "\nverdict: STOP\n";
        return kInputError;
      }
      add_swept_jacobians_to_json(doc, model, sjws);
    }
    if (scaled)
      doc["speed_scale"] = {{"scale", scaled->scale},
                            {"stop", scaled->verdict == Verdict::Stop},
                            {"cycles", scaled->cycles},
                            {"full_cycles", scaled->full_cycles},
                            {"pair_checks", scaled->pair_checks},
                            {"ramp", scaled->ramp},
                            {"out_of_budget", scaled->out_of_budget},
                            {"us", scaled_us}};
    std::cout << doc.dump() << "\n";
  } else {
    print_pair_table(model, ws, -1);
    std::printf("\n%zu pairs (%d exact, %d lower bounds only), safety distance %.4f m, cycle %.1f us\n",
                model.pairs().size(), result.pairs_converged, result.pairs_bounded, model.safety_distance(), us);
    if (result.pairs_subdivided > 0)
      std::printf("%d stopping pairs subdivided into %d sub-boxes (--subdivide)\n", result.pairs_subdivided,
                  result.subdivision_boxes);
#ifdef KINSWEEP_CLI_CLOUD
    if (cloud) {
      const SensedWorld& w = *cloud->world;
      const CloudFilterStats& st = cloud->report.stats;
      std::printf("\ncloud %s: attached to '%s', checked in '%s': %zu points in, %zu used (%zu non-finite, %zu self-filtered), "
                  "%zu cells; inflation %.4f m, stop time %.3f s\n",
                  cloud->file.c_str(), model.frame(w.attached_frame(0)).name.c_str(),
                  model.frame(w.check_frame(0)).name.c_str(), st.points_in, st.points_used,
                  st.non_finite, st.self_filtered, cloud->report.cells,
                  sws->pairs().empty() ? 0.0 : sws->pairs()[0].inflation, sws->result().stop_time);
      print_cloud_table(model, *sws, 10);
      std::printf("%zu cloud pairs (%d exact, %d lower bounds only)\n", sws->pairs().size(), sws->result().exact,
                  sws->result().bounded);
    }
    if (tracked) {
      const TrackedResult& t = tws->result();
      std::printf("\ntracked %s: %zu objects, age %.3f s, swept over a stop time of %.3f s\n",
                  cloud_options->tracked.c_str(), tracked_file.objects.size(), tracked_file.age, t.stop_time);
      if (t.closest >= 0) {
        const TrackedPair& p = tws->pairs()[static_cast<std::size_t>(t.closest)];
        std::printf("nearest: %s to %s, %.6f m%s\n", tracked_file.objects[static_cast<std::size_t>(p.object)].name.c_str(),
                    model.body(p.body).name.c_str(), p.distance.distance,
                    p.distance.distance <= model.safety_distance() ? "  <= safety distance" : "");
      }
      std::printf("%zu tracked pairs (%d exact, %d lower bounds only)\n", tws->pairs().size(), t.exact, t.bounded);
    }
#endif
    if (scaled && scaled->verdict == Verdict::Safe)
      std::printf("speed scale: %.4f of the velocities certified SAFE%s (%d cycles: %d full, %d pair checks%s, %.1f us)\n",
                  scaled->scale, scaled->ramp ? ", and every slower speed" : "", scaled->cycles, scaled->full_cycles,
                  scaled->pair_checks, scaled->out_of_budget ? ", out of budget" : "", scaled_us);
    else if (scaled)
      std::printf("speed scale: STOP, no fraction of the velocities certified (%d cycles: %d full, %d pair checks%s, %.1f us)\n",
                  scaled->cycles, scaled->full_cycles, scaled->pair_checks,
                  scaled->out_of_budget ? ", out of budget" : "", scaled_us);
    std::printf("verdict: %s\n", result.verdict == Verdict::Stop ? "STOP" : "SAFE");
  }
  return result.verdict == Verdict::Stop ? kStop : kSafe;
}

namespace {

struct CheckCommand {
  ModelOptions model;
  std::string state;
  bool json = false, jacobians = false, speed = false;
  CycleOptions cycle;
  SpeedScalingOptions speed_options;
#ifdef KINSWEEP_CLI_CLOUD
  CloudOptions cloud;
#endif
  int run() const {
#ifdef KINSWEEP_CLI_CLOUD
    const CloudOptions* c = &cloud;
#else
    const CloudOptions* c = nullptr;
#endif
    return run_check(model, state, json, cycle, c, speed ? &speed_options : nullptr, jacobians);
  }
};

// check and sweep share their options; sweep adds --json and --jacobians.
std::pair<CLI::App*, CommandRunner> add_check(CLI::App& app, bool sweep) {
  auto command = std::make_shared<CheckCommand>();
  CLI::App* sub = sweep ? app.add_subcommand("sweep", "One monitor cycle, printing every swept volume and pair distance")
                        : app.add_subcommand("check", "One monitor cycle: pair table, nearest first, and the verdict "
                                                      "(exit 0 safe, 3 stop, 2 input error)");
  add_model_options(*sub, command->model);
  sub->add_option("--state", command->state, "STATE.json")->required();
  if (sweep) {
    sub->add_flag("--json", command->json, "Print the JSON contract (docs/cli.md)");
    sub->add_flag("--jacobians", command->jacobians,
                  "With --json: every refined pair's static distance and its gradient over the joints, and its swept distance's gradient in the positions and velocities (docs/jacobians.md)");
  }
  add_cycle_options(*sub, command->cycle);
  add_speed_scale_options(*sub, command->speed, command->speed_options);
#ifdef KINSWEEP_CLI_CLOUD
  add_cloud_options(*sub, command->cloud);
#endif
  return {sub, [command] { return command->run(); }};
}

const RegisterCommand check_registration{[](CLI::App& app) { return add_check(app, false); }};
const RegisterCommand sweep_registration{[](CLI::App& app) { return add_check(app, true); }};

}  // namespace

}  // namespace kinsweep::cli
