// The sensed-cloud options of the commands (--cloud, --depth, --camera, ...): parsing, and
// loading them into a SensedWorld with its first snapshot. Shared by check and sweep, and
// meant for serve, overlay, render and export. Contract: docs/cli.md, docs/sensed-world.md.
#pragma once

#include <CLI/CLI.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "kinsweep/monitor/sensed_world.hpp"

namespace kinsweep::cli {

struct CloudOptions {
  std::string cloud;          ///< .pcd .ply .bt .ot, in the sensor's frame
  std::string depth;          ///< .png .tiff depth image (needs --camera for the intrinsics)
  std::string camera;         ///< CAMERA.json: the sensor's pose (and intrinsics)
  std::string capture_state;  ///< STATE.json at capture (default: the checked state)
  double point_radius = 0.01;
  double resolution = 0.02;
  double depth_scale = 0.001;
  double obstacle_speed = 0.0;
  double cloud_age = 0.0;
  double horizon = std::numeric_limits<double>::quiet_NaN();
  double self_padding = 0.02;
  bool no_self_filter = false;
  bool unknown_as_occupied = false;
  std::vector<double> region;  ///< xmin ymin zmin xmax ymax zmax in the camera frame
  std::string tracked;         ///< TRACKED.json: tracked objects in the root frame

  bool given() const { return !cloud.empty() || !depth.empty(); }
};

/// Adds the cloud options to a subcommand.
void add_cloud_options(CLI::App& app, CloudOptions& options);

/// A loaded sensed world: one sensor, its first snapshot published.
struct LoadedCloud {
  std::unique_ptr<SensedWorld> world;
  IngestReport report;
  std::string file;            ///< the cloud or depth file
  SensedOptions sensed;        ///< now = --cloud-age (capture at 0), horizon
};

/// Reads the file and the camera, builds the SensedWorld (one sensor) and ingests the
/// cloud at the capture state. Throws Error naming the file and field (a bad file, a NaN
/// pose, an unknown frame, a missing --camera for --depth).
LoadedCloud load_cloud(const Model& model, const State& state, const CloudOptions& options);

}  // namespace kinsweep::cli
