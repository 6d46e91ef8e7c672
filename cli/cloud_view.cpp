#include "cloud_view.hpp"

#include <algorithm>
#include <cmath>

#include "cloud_options.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/viz/camera_file.hpp"
#include "kinsweep/viz/frame_poses.hpp"

namespace kinsweep::cli {

void add_cloud_view_options(CLI::App& app, CloudViewOptions& o) {
  app.add_option("--cloud", o.cloud, "Sensed cloud (.pcd, .ply, .bt, .ot) in the sensor's frame");
  app.add_option("--depth", o.depth, "Depth image (16-bit PNG/TIFF, or float TIFF in metres) of the sensor camera");
  app.add_option("--sensor", o.sensor, "CAMERA.json of the sensor (default: --camera)");
  app.add_option("--capture-state", o.capture_state, "STATE.json at capture (default: the shown state)");
  app.add_option("--depth-scale", o.depth_scale, "Metres per unit of a 16-bit depth image (default 0.001)");
  app.add_option("--resolution", o.resolution, "Voxel edge of the obstacle cells [m] (default 0.02)");
  app.add_option("--point-radius", o.point_radius, "Radius of every sensed point [m] (default 0.01)");
  app.add_option("--self-padding", o.self_padding, "Points this near the robot's bodies are its own [m] (default 0.02)");
  app.add_flag("!--no-self-filter", o.self_filter, "Keep the points on the robot's own bodies");
}

CloudView load_cloud_view(const Model& model, const State& state, const CloudViewOptions& o, const viz::Camera* camera) {
  require(o.cloud.empty() || o.depth.empty(), "--cloud and --depth: give one");
  CloudView view;
  if (!o.any()) return view;
  std::optional<viz::Camera> own;
  if (!o.sensor.empty()) own = viz::load_camera(o.sensor);
  const viz::Camera* sensor = own ? &*own : camera;
  require(sensor != nullptr, "--cloud/--depth need the sensor's pose: give --sensor CAM.json (or --camera)");

  const State capture = o.capture_state.empty() ? state : load_state(o.capture_state, model);
  const std::vector<Isometry> X_root_frame = viz::frame_poses(model, capture);
  const SensorPlacement at = sensor_placement(model, *sensor, o.sensor.empty() ? "--camera" : o.sensor);
  const Isometry X_root_sensor = X_root_frame[static_cast<std::size_t>(model.find_frame(at.frame))] * at.X_frame_sensor;

  const SensorPoints read = read_sensor_points(o.cloud, o.depth, sensor, o.depth_scale);
  const PointCloud& cloud = read.cloud;
  view.read = cloud.points.size();
  // The robot's own points at the capture configuration.
  std::vector<Ssch> self;
  if (o.self_filter)
    for (const BodyIndex b : indices<BodyIndex>(model.bodies().size()))
      if (model.moves_in_root(b)) self.push_back(transformed(X_root_frame[model.body(b).frame.index()], model.body(b).shape));
  CloudFilter filter;
  filter.self_bodies = self;
  filter.self_padding = o.self_padding;
  view.stats = filter_cloud(cloud.points, X_root_sensor, filter, view.points_root);
  view.cells_root =
      ObstacleCloud::build(view.points_root, {.resolution = o.resolution, .point_radius = read.point_radius(o.point_radius)});
  return view;
}

std::vector<SschView> root_volumes(const Model& model, const Workspace& ws) {
  std::vector<SschView> v;
  for (const BodyIndex body : indices<BodyIndex>(model.bodies().size())) {
    if (!model.moves_in_root(body)) continue;  // the cloud sees the environment itself
    v.push_back(ws.volume(body, ws.levels(body) - 1));
  }
  return v;
}

std::vector<BodyCloudDistance> body_cloud_distances(const Model& model, const Workspace& ws, const ObstacleCloud& cells) {
  std::vector<BodyCloudDistance> out;
  if (cells.empty()) return out;
  CloudQueryScratch scratch(std::max(64, cells.depth()));
  for (const BodyIndex body : indices<BodyIndex>(model.bodies().size())) {
    if (!model.moves_in_root(body)) continue;
    out.push_back({body, cloud_distance(ws.volume(body, ws.levels(body) - 1), cells, {}, scratch)});
  }
  std::sort(out.begin(), out.end(),
            [](const BodyCloudDistance& a, const BodyCloudDistance& b) { return a.distance.distance < b.distance.distance; });
  return out;
}

}  // namespace kinsweep::cli
