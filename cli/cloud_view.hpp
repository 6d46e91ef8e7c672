// A sensed cloud for the viewing commands (serve, overlay, render, export): read from a
// cloud file or a depth image, placed in the root frame through the sensor's camera file,
// the robot's own points removed at the state's configuration, and its obstacle cells.
// Display only: the monitor's sensed world (cloud_options.hpp) decides verdicts; the
// points are read and the sensor placed by the same routines (read_sensor_points,
// sensor_placement), so an OctoMap's leaves are grown alike.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/sensing/cloud_distance.hpp"
#include "kinsweep/sensing/cloud_filter.hpp"
#include "kinsweep/sensing/obstacle_cloud.hpp"
#include "kinsweep/viz/camera.hpp"

namespace kinsweep::cli {

struct CloudViewOptions {
  std::string cloud;   ///< .pcd, .ply, .bt, .ot in the sensor's frame
  std::string depth;   ///< depth image (16-bit PNG/TIFF or float TIFF), intrinsics from the sensor camera
  std::string sensor;  ///< CAMERA.json of the sensor; empty: the command's --camera
  std::string capture_state;  ///< STATE.json at capture (an attached sensor's pose, the self filter); empty: the command's state
  double depth_scale = 0.001;
  double resolution = 0.02;
  double point_radius = 0.01;
  double self_padding = 0.02;
  bool self_filter = true;
  bool any() const { return !cloud.empty() || !depth.empty(); }
};

/// Adds --cloud, --depth, --sensor, --capture-state, --depth-scale, --resolution,
/// --point-radius, --self-padding, --no-self-filter.
void add_cloud_view_options(CLI::App& app, CloudViewOptions& options);

struct CloudView {
  std::vector<Vec3> points_root;  ///< finite points kept by the filters, root frame
  ObstacleCloud cells_root;       ///< their cell balls, root frame
  CloudFilterStats stats;
  std::size_t read = 0;           ///< points in the file (NaN included)
};

/// Reads and places the cloud. `camera` is the command's camera (used when --sensor is not
/// given); a sensor attached to a link is placed at the capture configuration (--capture-state,
/// else `state`), and the self filter takes the bodies there. Throws Error naming the file or
/// option.
CloudView load_cloud_view(const Model& model, const State& state, const CloudViewOptions& options,
                          const viz::Camera* camera);

/// Per body with a moving joint on its path: the certified distance from its root-frame swept
/// volume (after run_cycle on `ws`, VolumeSet::Every) to the cells, and the witnesses.
struct BodyCloudDistance {
  BodyIndex body;
  CloudDistance distance;
};
std::vector<BodyCloudDistance> body_cloud_distances(const Model& model, const Workspace& ws, const ObstacleCloud& cells);

/// The swept volumes of the robot's bodies (a moving joint on their path) in the root frame,
/// as views into `ws`: what cloud points are measured against.
std::vector<SschView> root_volumes(const Model& model, const Workspace& ws);

}  // namespace kinsweep::cli
