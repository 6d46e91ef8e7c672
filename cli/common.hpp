// Shared pieces of the kinsweep commands: model loading options, tables, exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <string>
#include <vector>

#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/monitor/speed_scaling.hpp"

namespace kinsweep::cli {

/// Exit codes of every command.
enum Exit : int { kSafe = 0, kFailure = 1, kInputError = 2, kStop = 3 };

struct ModelOptions {
  std::string model;
  std::string srdf;
  std::string revolute_op;            ///< global override of the revolute operation
  std::vector<std::string> joint_ops; ///< "joint=op" per-joint overrides
  std::string vehicle_op;             ///< planar joints: vehicle operation
  std::vector<std::string> package_paths;  ///< "NAME=DIR": package:// roots
};

/// Adds MODEL and the options of ModelOptions to a subcommand.
void add_model_options(CLI::App& app, ModelOptions& options, bool model_positional = true);

/// Loads the model (URDF or native YAML) with the options applied; a model file's home
/// posture goes to `home` when given. Throws Error.
Model load(const ModelOptions& options, std::map<std::string, double>* home = nullptr);

/// The bundled demo model (models/justin_like), found beside the binary or in the source tree.
std::string bundled_model_path();

/// Prints the pair table, nearest first, at most `limit` rows (all when limit < 0).
void print_pair_table(const Model& model, const Workspace& ws, int limit);

int run_demo(const ModelOptions& options, int steps, int every);
/// Adds --budget-us and --refine-below (CycleOptions) to a subcommand.
void add_cycle_options(CLI::App& app, CycleOptions& cycle);
struct CloudOptions;  // cloud_options.hpp
/// Adds --speed-scale and its limits (SpeedScalingOptions) to check or sweep.
void add_speed_scale_options(CLI::App& app, bool& enabled, SpeedScalingOptions& options);
/// check (json false) and sweep (json true); with a sensed cloud when `cloud` gives one,
/// the speed-scaling query (docs/speed-scaling.md) when `scaling` is given, and with
/// `jacobians` (JSON only) every refined pair's static distance gradient (docs/jacobians.md).
int run_check(const ModelOptions& options, const std::string& state_path, bool json, const CycleOptions& cycle = {},
              const CloudOptions* cloud = nullptr, const SpeedScalingOptions* scaling = nullptr, bool jacobians = false);

struct FitCommand {
  int points = 12;             ///< most points per fitted body
  std::string method = "greedy";
  std::string out;             ///< output model file (default: beside the URDF)
};
int run_fit(const ModelOptions& options, const FitCommand& command);
struct BenchOptions {
  bool json = false;
  int cycles = 2000;              ///< timed cycles per row, after warm-up
  std::vector<std::string> rows;  ///< run only these rows (all when empty)
  bool baselines = true;          ///< time Bullet and FCL
  std::size_t max_points = WorkspaceOptions{}.max_points_per_volume;  ///< per-volume point cap
  int reduction_queries = WorkspaceOptions{}.reduction_hull_queries;  ///< hull queries per reduction
  double refine_below = CycleOptions{}.refine_below;  ///< [m] pairs bounded above this are not refined
  double budget_us = 0.0;  ///< > 0: also time budgeted cycles and report their p99.9
  bool verdict = true;     ///< also time the verdict cycle
  bool lift = true;        ///< WorkspaceOptions::lift_fixed_bodies
  // The cloud section (bench_cloud.hpp): --cloud adds it, --cloud-only runs it alone.
  bool cloud = false, cloud_only = false;
  std::vector<std::string> cloud_frames;  ///< PCD frames (default: the Kinect frames)
  int cloud_reps = 30;                    ///< timed ingests per frame
  bool cloud_scaling = true;              ///< the points and resolution sweeps
};
int run_bench(const std::string& bench_path, const BenchOptions& options);

}  // namespace kinsweep::cli
