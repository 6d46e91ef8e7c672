// The sensed-cloud options of the commands (--cloud, --depth, --camera, ...): parsing, and
// loading them into a SensedWorld with its first snapshot (check and sweep). Reading a
// sensor's points and placing the sensor are shared with the viewing commands
// (cloud_view.hpp). Contract: docs/cli.md, docs/sensed-world.md.
#pragma once

#include <CLI/CLI.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "kinsweep/monitor/sensed_world.hpp"
#include "kinsweep/sensor_io/cloud_file.hpp"
#include "kinsweep/sensor_io/depth_image.hpp"
#include "kinsweep/viz/camera.hpp"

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

/// Where a sensor is: the frame its camera file attaches it to (`frame` + `T_camera_frame`),
/// else the root (`T_camera_root`), and its pose there. `where` names the camera file in
/// the error for a frame the model lacks.
struct SensorPlacement {
  std::string frame;
  Isometry X_frame_sensor = Isometry::Identity();
};
SensorPlacement sensor_placement(const Model& model, const viz::Camera& camera, const std::string& where);

/// A sensor's points, in its own frame (NaN entries kept): a cloud file (.pcd .ply .bt
/// .ot), or a depth image back-projected with `camera`'s intrinsics and distortion.
struct SensorPoints {
  PointCloud cloud;
  DepthIntrinsics intrinsics;  ///< of a depth image
  /// An OctoMap's leaf edge (0 otherwise): a leaf centre stands for its whole leaf, so a
  /// point radius of at least half its diagonal keeps containment.
  double leaf = 0.0;
  double point_radius(double r) const;
};
/// Throws Error naming the file (or the missing camera of a depth image).
SensorPoints read_sensor_points(const std::string& cloud, const std::string& depth, const viz::Camera* camera,
                                double depth_scale);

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
