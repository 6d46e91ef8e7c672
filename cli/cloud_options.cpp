#include "cloud_options.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/sensor_io/cloud_file.hpp"
#include "kinsweep/sensor_io/depth_image.hpp"
#include "kinsweep/viz/camera_file.hpp"

namespace kinsweep::cli {

SensorPlacement sensor_placement(const Model& model, const viz::Camera& camera, const std::string& where) {
  if (camera.attached_frame.empty()) return {model.frames()[0].name, camera.X_camera_root.inverse()};
  require(model.find_frame(camera.attached_frame) >= 0,
          where + ": frame: unknown frame '" + camera.attached_frame + "' in model '" + model.name() + "'");
  return {camera.attached_frame, camera.X_camera_frame.inverse()};
}

double SensorPoints::point_radius(double r) const { return leaf > 0.0 ? std::max(r, leaf * std::sqrt(3.0) / 2.0) : r; }

SensorPoints read_sensor_points(const std::string& cloud, const std::string& depth, const viz::Camera* camera,
                                double depth_scale) {
  SensorPoints out;
  if (!cloud.empty()) {
    out.cloud = read_cloud(cloud, &out.leaf);
    return out;
  }
  require(camera != nullptr, depth + ": a depth image needs the sensor's camera file (its intrinsics)");
  const viz::Intrinsics& in = camera->intrinsics;
  DepthIntrinsics& di = out.intrinsics;
  di.width = in.width;
  di.height = in.height;
  di.fx = in.fx;
  di.fy = in.fy;
  di.cx = in.cx;
  di.cy = in.cy;
  if (std::any_of(in.distortion.begin(), in.distortion.end(), [](double k) { return k != 0.0; }))
    di.distortion.assign(in.distortion.begin(), in.distortion.end());
  DepthOptions d;
  d.depth_scale = depth_scale;
  out.cloud = read_depth_image(depth, di, d);
  return out;
}

void add_cloud_options(CLI::App& app, CloudOptions& o) {
  auto* cloud = app.add_option("--cloud", o.cloud, "Sensed point cloud (.pcd .ply .bt .ot) in the sensor's frame");
  auto* depth = app.add_option("--depth", o.depth, "Depth image (.png .tiff), back-projected with --camera's intrinsics");
  cloud->excludes(depth);
  app.add_option("--camera", o.camera,
                 "CAMERA.json: the sensor's pose (T_camera_root, or frame + T_camera_frame) and intrinsics; "
                 "without it a --cloud is in the root frame");
  app.add_option("--point-radius", o.point_radius, "Radius of each sensed point [m] (sensor noise; default 0.01)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--resolution", o.resolution, "Voxel edge of the obstacle cells [m] (default 0.02)")
      ->check(CLI::PositiveNumber);
  app.add_option("--depth-scale", o.depth_scale, "Metres per unit of a 16-bit depth image (default 0.001)")
      ->check(CLI::PositiveNumber);
  app.add_option("--obstacle-speed", o.obstacle_speed, "Bound on the obstacles' speed [m/s] (1.6 walking, 2.0 hands)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--cloud-age", o.cloud_age, "Age of the cloud at the checked state [s] (default 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--horizon", o.horizon, "Time to standstill of joints given as intervals [s] (needed with --obstacle-speed)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--tracked", o.tracked, "Tracked objects (TRACKED.json, root frame) swept until standstill")
      ->check(CLI::ExistingFile);
  app.add_option("--capture-state", o.capture_state, "STATE.json at capture (default: --state's positions)");
  app.add_option("--self-padding", o.self_padding, "Points within this of the robot at capture are its own [m] (0.02)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--no-self-filter", o.no_self_filter, "Keep the robot's own points (they then stop it)");
  app.add_flag("--unknown-as-occupied", o.unknown_as_occupied,
               "Depth pixels without a reading fill their rays inside --region with obstacles");
  app.add_option("--region", o.region, "Box of the unknown space in the camera frame: xmin ymin zmin xmax ymax zmax [m]")
      ->expected(6);
}

LoadedCloud load_cloud(const Model& model, const State& state, const CloudOptions& o) {
  LoadedCloud out;
  out.file = o.cloud.empty() ? o.depth : o.cloud;
  require(o.given(), "no --cloud or --depth given");
  require(!(o.unknown_as_occupied && !o.cloud.empty()), "--unknown-as-occupied: needs a --depth image");
  require(!o.unknown_as_occupied || o.region.size() == 6, "--unknown-as-occupied: needs --region xmin ymin zmin xmax ymax zmax");
  require(o.depth.empty() || !o.camera.empty(), o.depth + ": --depth needs --camera (the intrinsics)");

  SensorSpec spec;
  spec.name = std::filesystem::path(out.file).filename().string();
  spec.frame = model.frames()[0].name;
  viz::Camera camera;
  if (!o.camera.empty()) {
    camera = viz::load_camera(o.camera);  // errors name the file and field
    const SensorPlacement at = sensor_placement(model, camera, o.camera);
    spec.frame = at.frame;
    spec.X_frame_sensor = at.X_frame_sensor;
  }
  spec.cells.resolution = o.resolution;
  spec.obstacle_speed = o.obstacle_speed;
  spec.self_filter = !o.no_self_filter;
  spec.self_padding = o.self_padding;

  const SensorPoints read = read_sensor_points(o.cloud, o.depth, o.camera.empty() ? nullptr : &camera, o.depth_scale);
  spec.cells.point_radius = read.point_radius(o.point_radius);
  std::vector<Vec3> p_sensor = read.cloud.points;
  if (o.unknown_as_occupied) {
    UnknownSpace u;
    u.lo = Vec3(o.region[0], o.region[1], o.region[2]);
    u.hi = Vec3(o.region[3], o.region[4], o.region[5]);
    require((u.lo.array() <= u.hi.array()).all(), "--region: min corner above max corner");
    u.spacing = o.resolution;
    add_unknown_space(read.cloud, read.intrinsics, u, p_sensor);
  }

  try {
    out.world = std::make_unique<SensedWorld>(model, std::vector<SensorSpec>{spec});
  } catch (const Error& e) {
    throw Error((o.camera.empty() ? out.file : o.camera) + ": " + e.what());
  }
  const State capture = o.capture_state.empty() ? state : load_state(o.capture_state, model);
  try {
    out.report = out.world->feed(0).ingest(p_sensor, capture, 0.0);
  } catch (const Error& e) {
    throw Error((o.capture_state.empty() ? out.file : o.capture_state) + ": " + e.what());
  }
  out.sensed.now = o.cloud_age;
  out.sensed.horizon = o.horizon;
  return out;
}

}  // namespace kinsweep::cli
