// The cloud section of `kinsweep bench` (--cloud, --cloud-only): ingest of a sensed
// frame into an ObstacleCloud snapshot, the per-cycle cloud check of the moving bodies,
// FCL's OcTree distance and a brute-force reference on the same frame and bodies, and
// the scaling against points and resolution. Method and figures: docs/performance.md#sensed-clouds.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common.hpp"

namespace kinsweep::cli {

struct CloudBenchOptions {
  std::vector<std::string> frames;  ///< PCD files; empty: the three Kinect frames of tests/data/sensors
  int reps = 30;                    ///< timed ingests per frame (decode: reps / 3, at least 3)
  int cycles = 2000;                ///< timed cycle checks
  bool scaling = true;              ///< the points and resolution sweeps
  bool baselines = true;            ///< FCL's OcTree distance
  double resolution = 0.02;         ///< voxel edge [m]
  double point_radius = 0.01;       ///< sensor noise [m]
};

/// Runs the section on `model` (loaded as the benchmark row) in `state`; the JSON of
/// docs/performance.md#sensed-clouds. Throws Error for an unreadable frame.
nlohmann::json run_cloud_bench(const Model& model, const State& state, const WorkspaceOptions& workspace,
                               const CloudBenchOptions& options);

/// The section as text.
void print_cloud_bench(const nlohmann::json& cloud);

}  // namespace kinsweep::cli
