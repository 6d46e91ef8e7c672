// kinsweep: conservative continuous collision checks of kinematic trees.
#include <cstdio>
#include <iostream>

#include "common.hpp"
#include "registry.hpp"
#ifdef KINSWEEP_CLI_CLOUD
#include "cloud_options.hpp"
#endif
#include "kinsweep/core/error.hpp"

int main(int argc, char** argv) {
  using namespace kinsweep::cli;
  CLI::App app{"kinsweep: real-time conservative continuous collision detection for kinematic trees"};
  app.require_subcommand(1);

  ModelOptions demo_options;
  int demo_steps = 250, demo_every = 10;
  CLI::App* demo = app.add_subcommand("demo", "Run a scripted motion of the bundled Justin-class model, one monitor cycle per step");
  add_model_options(*demo, demo_options, false);
  demo->add_option("--steps", demo_steps, "Number of cycles")->check(CLI::PositiveNumber);
  demo->add_option("--every", demo_every, "Print a row every N cycles")->check(CLI::PositiveNumber);

  ModelOptions check_options;
  std::string check_state;
  CLI::App* check = app.add_subcommand("check", "One monitor cycle: pair table, nearest first, and the verdict (exit 0 safe, 3 stop, 2 input error)");
  add_model_options(*check, check_options);
  check->add_option("--state", check_state, "STATE.json")->required();
  kinsweep::CycleOptions check_cycle;
  add_cycle_options(*check, check_cycle);
  bool check_speed = false;
  kinsweep::SpeedScalingOptions check_speed_options;
  add_speed_scale_options(*check, check_speed, check_speed_options);
#ifdef KINSWEEP_CLI_CLOUD
  CloudOptions check_cloud;
  add_cloud_options(*check, check_cloud);
#endif

  ModelOptions sweep_options;
  std::string sweep_state;
  bool sweep_json = false;
  CLI::App* sweep = app.add_subcommand("sweep", "One monitor cycle, printing every swept volume and pair distance");
  add_model_options(*sweep, sweep_options);
  sweep->add_option("--state", sweep_state, "STATE.json")->required();
  sweep->add_flag("--json", sweep_json, "Print the JSON contract (docs/cli.md)");
  kinsweep::CycleOptions sweep_cycle;
  add_cycle_options(*sweep, sweep_cycle);
  bool sweep_speed = false;
  kinsweep::SpeedScalingOptions sweep_speed_options;
  add_speed_scale_options(*sweep, sweep_speed, sweep_speed_options);
#ifdef KINSWEEP_CLI_CLOUD
  CloudOptions sweep_cloud;
  add_cloud_options(*sweep, sweep_cloud);
#endif

  std::string bench_file;
  BenchOptions bench_options;
  bool bench_no_baselines = false;
  CLI::App* bench = app.add_subcommand("bench", "Reproduce the paper's Fig. 8 from a benchmark file, with Bullet and FCL distance baselines");
  bench->add_option("bench", bench_file, "Benchmark file (e.g. bench/fig8.json)")->required();
  bench->add_flag("--json", bench_options.json, "Print JSON (docs/performance.md)");
  bench->add_option("--cycles", bench_options.cycles, "Timed cycles per row, after warm-up")->check(CLI::PositiveNumber);
  bench->add_option("--row", bench_options.rows, "Run only this row (repeatable)");
  bench->add_flag("--no-baselines", bench_no_baselines, "Skip the Bullet and FCL distance baselines");
  bench->add_option("--max-points", bench_options.max_points, "Point cap per swept volume (0: none)");
  bench->add_option("--refine-below", bench_options.refine_below, "Refine only pairs whose lower bound is below this [m]");
  bench->add_flag("!--no-verdict", bench_options.verdict, "Skip the verdict-cycle timings");
  bench->add_flag("!--no-lift", bench_options.lift,
                  "Check every pair in its common frame (no environment lifted through the mobile base)");
  bench->add_option("--budget-us", bench_options.budget_us, "Also time cycles with this distance budget [us] and report p99.9")
      ->check(CLI::PositiveNumber);
  bench->add_flag("--cloud", bench_options.cloud, "Also run the sensed-cloud section (docs/performance.md#sensed-clouds)");
  bench->add_flag("--cloud-only", bench_options.cloud_only, "Run only the sensed-cloud section");
  bench->add_option("--cloud-frame", bench_options.cloud_frames, "PCD frame for the cloud section (repeatable)");
  bench->add_option("--cloud-reps", bench_options.cloud_reps, "Timed ingests per frame")->check(CLI::PositiveNumber);
  bench->add_flag("!--no-cloud-scaling", bench_options.cloud_scaling, "Skip the cloud scaling sweeps");

  ModelOptions fit_options;
  FitCommand fit_command;
  CLI::App* fit = app.add_subcommand("fit", "Fit conservative SSCHs of at most N points to every collision body and write a model file");
  add_model_options(*fit, fit_options);
  fit->add_option("--points", fit_command.points, "Most points per body (default 12)");
  fit->add_option("--method", fit_command.method, "greedy (tightest) or directions (fastest)");
  fit->add_option("--out", fit_command.out, "Output model file (default: MODEL.fitted.yaml beside the URDF)");

  // Commands that register themselves (cli/registry.hpp), in link order.
  std::vector<std::pair<CLI::App*, CommandRunner>> registered;
  for (const CommandSetup& setup : registered_commands()) registered.push_back(setup(app));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kInputError;
  }

  try {
    if (*demo) {
      if (demo_options.model.empty()) demo_options.model = bundled_model_path();
      return run_demo(demo_options, demo_steps, demo_every);
    }
#ifdef KINSWEEP_CLI_CLOUD
    if (*check)
      return run_check(check_options, check_state, false, check_cycle, &check_cloud,
                       check_speed ? &check_speed_options : nullptr);
    if (*sweep)
      return run_check(sweep_options, sweep_state, sweep_json, sweep_cycle, &sweep_cloud,
                       sweep_speed ? &sweep_speed_options : nullptr);
#else
    if (*check)
      return run_check(check_options, check_state, false, check_cycle, nullptr, check_speed ? &check_speed_options : nullptr);
    if (*sweep)
      return run_check(sweep_options, sweep_state, sweep_json, sweep_cycle, nullptr,
                       sweep_speed ? &sweep_speed_options : nullptr);
#endif
    if (*fit) return run_fit(fit_options, fit_command);
    for (const auto& [sub, runner] : registered)
      if (sub->parsed()) return runner();
    if (*bench) {
      bench_options.baselines = !bench_no_baselines;
      return run_bench(bench_file, bench_options);
    }
  } catch (const kinsweep::Error& e) {
    std::cerr << "kinsweep: error: " << e.what() << "\nverdict: STOP\n";
    return kInputError;
  } catch (const std::exception& e) {
    std::cerr << "kinsweep: error: " << e.what() << "\nverdict: STOP\n";
    return kInputError;
  }
  return kFailure;
}
