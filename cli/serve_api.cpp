#include "serve_api.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/viz/camera_file.hpp"
#include "kinsweep/viz/camera_pose.hpp"
#include "kinsweep/viz/cloud_draw.hpp"
#include "kinsweep/viz/frame_poses.hpp"
#include "kinsweep/viz/labels_file.hpp"
#include "kinsweep/viz/mesh_export.hpp"
#include "kinsweep/viz/render.hpp"
#include "kinsweep/viz/scene.hpp"

namespace kinsweep::cli {
namespace {

using json = nlohmann::json;

constexpr std::size_t kNearestPairs = 5;  // pairs the page highlights
constexpr std::size_t kNearestCloud = 5;  // bodies whose nearest cloud point the page marks
constexpr double kCloudSpan = 0.5;        // [m] the page's ramp: red at 0, blue from here

std::string base64(const void* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string s;
  s.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t triple = (std::uint32_t{bytes[i]} << 16) | ((i + 1 < size ? bytes[i + 1] : 0u) << 8) |
                                 (i + 2 < size ? bytes[i + 2] : 0u);
    s += kAlphabet[(triple >> 18) & 63];
    s += kAlphabet[(triple >> 12) & 63];
    s += i + 1 < size ? kAlphabet[(triple >> 6) & 63] : '=';
    s += i + 2 < size ? kAlphabet[triple & 63] : '=';
  }
  return s;
}

std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  require(in.good(), path + ": cannot open " + what);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string mime_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  throw Error(path + ": camera image must be a .png or .jpg file");
}

json vec_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

const json& member(const json& doc, const char* key, const std::string& where) {
  require(doc.contains(key), where + ": missing '" + key + "'");
  return doc[key];
}

const char* kind_name(const Model& model, const Input& input) {
  switch (input.kind) {
    case InputKind::Planar: return "planar";
    case InputKind::Floating: return "floating";
    case InputKind::OneDof: break;
  }
  const JointKind kind = model.joint(input.joints.front()).kind;
  return kind == JointKind::Prismatic ? "prismatic" : "revolute";
}

/// The environment in brown; the robot's links alternate in brightness so neighbouring links
/// stay apart in the view.
void paint_bodies(const Model& model, std::vector<viz::NamedMesh>& meshes) {
  for (std::size_t b = 0; b < meshes.size(); ++b) {
    const Body& body = model.bodies()[b];
    if (!model.moves_in_root(BodyIndex(static_cast<int>(b)))) {  // the environment
      meshes[b].rgba = {0.55f, 0.42f, 0.30f, 1.0f};
    } else {
      const float k = (body.frame % 2 == 0) ? 0.78f : 0.68f;
      meshes[b].rgba = {k, k + 0.02f, k + 0.08f, 1.0f};
    }
  }
}

/// State paths in a labels document would name files on the server's disk; requests carry
/// their states inline.
void require_inline_states(const json& doc, const std::string& where) {
  const auto check = [](const json& d, const std::string& w) {
    require(!d.contains("state") || d["state"].is_object(), w + ".state: expected an inline state object");
  };
  check(doc, where);
  if (doc.contains("labels") && doc["labels"].is_array())
    for (std::size_t i = 0; i < doc["labels"].size(); ++i)
      if (doc["labels"][i].is_object()) check(doc["labels"][i], where + ": labels[" + std::to_string(i) + "]");
}

}  // namespace

ServeApi::ServeApi(Model model, ServeOptions options)
    : model_(std::move(model)), options_(std::move(options)), ws_(model_, WorkspaceOptions{.volumes = VolumeSet::Every}) {
  require(options_.segments >= 4, "--segments must be at least 4");
  if (!options_.image.empty()) {
    image_mime_ = mime_of(options_.image);
    image_bytes_ = read_file(options_.image, "camera image");
    image_bgr_ = cv::imread(options_.image, cv::IMREAD_COLOR);
    require(!image_bgr_.empty(), options_.image + ": not a readable image");
  }
  if (!options_.camera.empty()) {
    camera_ = viz::load_camera(options_.camera);
    intrinsics_ = camera_->intrinsics;
    if (!camera_->attached_frame.empty())
      require(model_.find_frame(camera_->attached_frame) >= 0,
              options_.camera + ": camera frame '" + camera_->attached_frame + "' is not a frame of model '" +
                  model_.name() + "'");
    if (has_image())
      require(image_bgr_.cols == intrinsics_.width && image_bgr_.rows == intrinsics_.height,
              options_.camera + ": intrinsics are " + std::to_string(intrinsics_.width) + "x" +
                  std::to_string(intrinsics_.height) + " but " + options_.image + " is " +
                  std::to_string(image_bgr_.cols) + "x" + std::to_string(image_bgr_.rows));
  } else {
    // No camera file: a pinhole guess with a ~53 degree field of view across the larger side;
    // labels still fit the pose, only less well if the guess is far off.
    const int w = has_image() ? image_bgr_.cols : 800;
    const int h = has_image() ? image_bgr_.rows : 600;
    intrinsics_.width = w;
    intrinsics_.height = h;
    intrinsics_.fx = intrinsics_.fy = std::max(w, h);
    intrinsics_.cx = 0.5 * (w - 1);
    intrinsics_.cy = 0.5 * (h - 1);
  }
  if (options_.cloud.any()) {
    // Captured at --capture-state, else the null configuration the page's sliders start at.
    cloud_ = load_cloud_view(model_, State::null(model_), options_.cloud, camera_ ? &*camera_ : nullptr);
    cloud_shown_ = viz::subsample(cloud_->points_root, options_.max_cloud_points);
  }
}

std::string ServeApi::cloud_bytes() const {
  std::vector<float> xyz;
  xyz.reserve(3 * cloud_shown_.size());
  for (const Vec3& p : cloud_shown_)
    for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(p[k]));
  return std::string(reinterpret_cast<const char*>(xyz.data()), xyz.size() * sizeof(float));  // x86: little-endian
}

json ServeApi::model_info() const {
  json inputs = json::array();
  for (const Input& input : model_.inputs()) {
    json entry = {{"name", input.name}, {"kind", kind_name(model_, input)}};
    if (input.limits) entry["limits"] = {input.limits->lo, input.limits->hi};
    inputs.push_back(std::move(entry));
  }
  json bodies = json::array();
  for (std::size_t b = 0; b < model_.bodies().size(); ++b) {
    const Body& body = model_.bodies()[b];
    bodies.push_back({{"name", body.name},
                      {"link", model_.frames()[body.frame].name},
                      {"environment", !model_.moves_in_root(BodyIndex(static_cast<int>(b)))}});
  }
  json info = {{"name", model_.name()},
               {"root", model_.frames()[0].name},
               {"safety_distance", model_.safety_distance()},
               {"inputs", std::move(inputs)},
               {"bodies", std::move(bodies)},
               {"pairs", model_.pairs().size()},
               {"intrinsics", viz::intrinsics_to_json(intrinsics_)},
               {"image", has_image() ? json{{"width", image_bgr_.cols}, {"height", image_bgr_.rows}} : json()},
               {"labels_file", !options_.labels.empty()},
               {"home", options_.home}};
  info["cloud"] = cloud_ ? json{{"points", cloud_shown_.size()},
                                {"points_kept", cloud_->points_root.size()},
                                {"points_read", cloud_->read},
                                {"self_filtered", cloud_->stats.self_filtered},
                                {"cells", cloud_->cells_root.cells().size()},
                                {"span", kCloudSpan}}
                         : json();
  if (camera_) {
    info["camera"] = viz::camera_to_json(*camera_);
    // The page draws in the root frame: an attached camera at the null configuration.
    Isometry X_camera_root = camera_->X_camera_root;
    if (!camera_->attached_frame.empty()) {
      const auto X_root_frame = viz::frame_poses(model_, State::null(model_));
      X_camera_root = camera_->X_camera_frame *
                      X_root_frame[static_cast<std::size_t>(model_.find_frame(camera_->attached_frame))].inverse();
    }
    info["T_camera_root"] = viz::transform_to_json(X_camera_root);
  }
  return info;
}

State ServeApi::state_of(const json& request) const {
  require(request.is_object(), "request: expected a JSON object {positions, velocities}");
  for (const auto& item : request.items())
    require(item.key() == "positions" || item.key() == "velocities" || item.key() == "intrinsics" ||
                item.key() == "T_camera_root" || item.key() == "swept",
            "request: unknown key '" + item.key() + "'");
  // The page's sliders, as a STATE.json document: parse_state checks names, types and values.
  json joints = json::object();
  const auto input_of = [&](const std::string& name, const std::string& where) -> const Input& {
    const auto i = model_.find_input(name);
    require(i >= 0, where + ": '" + name + "' is not a joint of model '" + model_.name() + "'");
    return model_.input(i);
  };
  if (request.contains("positions")) {
    const json& positions = request["positions"];
    require(positions.is_object(), "positions: expected an object {joint: value}");
    for (const auto& [name, value] : positions.items()) {
      const Input& input = input_of(name, "positions");
      json& entry = joints[name];
      entry = json::object();
      if (input.kind == InputKind::OneDof) {
        entry["position"] = value;
      } else if (input.kind == InputKind::Planar) {
        entry["pose"] = value;
      } else {
        require(value.is_object(), "positions." + name + ": expected {\"xyz\": [..], \"rpy\": [..]}");
        for (const auto& [key, v] : value.items()) {
          require(key == "xyz" || key == "rpy", "positions." + name + ": unknown key '" + key + "'");
          entry[key] = v;
        }
      }
    }
  }
  if (request.contains("velocities")) {
    const json& velocities = request["velocities"];
    require(velocities.is_object(), "velocities: expected an object {joint: value}");
    for (const auto& [name, value] : velocities.items()) {
      const Input& input = input_of(name, "velocities");
      require(input.kind != InputKind::Floating, "velocities." + name + ": floating joints take no velocity");
      json& entry = joints[name];
      if (!entry.is_object()) entry = json::object();
      // A 1-DOF joint is then at the braking interval of (position, velocity); a vehicle
      // brakes from (v, omega).
      entry["velocity"] = value;
      if (input.kind == InputKind::OneDof && !entry.contains("position")) entry["position"] = 0.0;
    }
  }
  return parse_state(json{{"joints", std::move(joints)}}, model_, "request");
}

json ServeApi::sweep(const json& request) {
  const State state = state_of(request);
  const viz::TessellationOptions tessellation{.segments = options_.segments};

  std::vector<viz::NamedMesh> meshes = viz::body_meshes(model_, state, tessellation);
  paint_bodies(model_, meshes);
  for (viz::NamedMesh& m : meshes) m.name = "body/" + m.name;

  std::lock_guard<std::mutex> lock(ws_mutex_);
  const CycleResult result = run_cycle(model_, state, ws_);
  require(result.error == StateError::None, "request: " + describe_error(model_, result));
  for (viz::NamedMesh& m : viz::swept_volume_meshes(model_, ws_, tessellation)) {
    m.name = "swept/" + m.name;
    meshes.push_back(std::move(m));
  }

  const auto model_pairs = model_.pairs();
  std::vector<std::size_t> order(model_pairs.size());
  std::iota(order.begin(), order.end(), 0);
  const auto distance = [&](std::size_t p) { return ws_.pairs()[p].distance.distance; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return distance(x) < distance(y); });
  json pairs = json::array(), nearest = json::array();
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const std::size_t p = order[rank];
    const BodyPair& pair = model_pairs[p];
    const DistanceResult& d = ws_.pairs()[p].distance;
    json entry = {{"a", model_.bodies()[pair.a].name},
                  {"b", model_.bodies()[pair.b].name},
                  {"frame", model_.frames()[pair.frame].name},
                  {"distance", d.distance},
                  {"exact", is_exact(d.status)}};
    if (rank < kNearestPairs) {
      // The pair distance is taken in the pair's common frame; the page draws the root-frame
      // volumes, so the line joins the closest points of those (a distance at most as large).
      const DistanceResult shown = ssch_distance(ws_.volume(pair.a, ws_.levels(pair.a) - 1),
                                                 ws_.volume(pair.b, ws_.levels(pair.b) - 1));
      json near = entry;
      near["witness_a"] = vec_json(shown.witness_a);
      near["witness_b"] = vec_json(shown.witness_b);
      nearest.push_back(std::move(near));
    }
    pairs.push_back(std::move(entry));
  }
  json cloud;
  if (cloud_) {
    // Per shown point, its distance to the nearest robot volume (capped where the ramp ends),
    // as float32 in base64; per body, the certified distance to the cells and the witnesses.
    const std::vector<double> d = viz::point_distances(cloud_shown_, root_volumes(model_, ws_), kCloudSpan);
    std::vector<float> f(d.begin(), d.end());
    json near = json::array();
    double min_distance = std::numeric_limits<double>::infinity();
    for (const BodyCloudDistance& b : body_cloud_distances(model_, ws_, cloud_->cells_root)) {
      min_distance = std::min(min_distance, b.distance.distance);
      if (near.size() >= kNearestCloud || b.distance.cell < 0) continue;
      near.push_back({{"body", model_.body(b.body).name},
                      {"distance", b.distance.distance},
                      {"exact", b.distance.exact},
                      {"witness_body", vec_json(b.distance.witness_body)},
                      {"witness_cloud", vec_json(b.distance.witness_cloud)}});
    }
    cloud = {{"distances_f32", base64(f.data(), f.size() * sizeof(float))},
             {"span", kCloudSpan},
             {"min_distance", std::isfinite(min_distance) ? json(min_distance) : json()},
             {"nearest", std::move(near)}};
  }
  return {{"verdict", result.verdict == Verdict::Stop ? "STOP" : "SAFE"},
          {"cloud", std::move(cloud)},
          {"min_distance", std::isfinite(result.min_distance) ? json(result.min_distance) : json()},
          {"safety_distance", model_.safety_distance()},
          {"pairs", std::move(pairs)},
          {"nearest", std::move(nearest)},
          {"gltf", viz::to_gltf(meshes)}};
}

json ServeApi::calibrate(const json& request) const {
  require(request.is_object(), "calibrate: expected a labels document {intrinsics, labels}");
  require_inline_states(request, "calibrate");

  viz::LabelsContext context;
  context.model = &model_;
  if (camera_ && !camera_->attached_frame.empty() && !request.contains("frame"))
    context.camera_frame = camera_->attached_frame;
  const viz::Labels labels = viz::parse_labels(request, context, "calibrate");
  const viz::CameraPose pose = viz::calibrate(labels.intrinsics, labels.correspondences);

  json residuals = json::array();
  for (std::size_t i = 0; i < pose.residuals_px.size(); ++i)
    residuals.push_back({{"residual_px", pose.residuals_px[i]}, {"inlier", static_cast<bool>(pose.inliers[i])}});
  json reply = {{"rms_px", pose.rms_px},
                {"labels", std::move(residuals)},
                {"inliers", pose.inlier_count},
                {"std_position_m", vec_json(pose.std_position_m)},
                {"std_rotation_deg", vec_json(pose.std_rotation_rad * (180.0 / M_PI))},
                {"condition_number", pose.condition_number},
                {"warnings", pose.warnings},
                {"intrinsics", viz::intrinsics_to_json(labels.intrinsics)}};
  if (labels.camera_frame.empty()) {
    reply["T_camera_root"] = viz::transform_to_json(pose.X_camera_ref);
  } else {
    // An attached camera: the page draws it where the labels' configuration puts it.
    const State state = request.contains("state") ? parse_state(request["state"], model_, "calibrate.state")
                                                  : State::null(model_);
    const auto X_root_frame = viz::frame_poses(model_, state);
    const Isometry& X_root_link = X_root_frame[static_cast<std::size_t>(model_.find_frame(labels.camera_frame))];
    reply["frame"] = labels.camera_frame;
    reply["T_camera_frame"] = viz::transform_to_json(pose.X_camera_ref);
    reply["T_camera_root"] = viz::transform_to_json(pose.X_camera_ref * X_root_link.inverse());
  }
  return reply;
}

std::vector<unsigned char> ServeApi::overlay_png(const json& request) {
  require(has_image(), "overlay: the server has no camera image (start it with --image)");
  require(request.is_object(), "overlay: expected {intrinsics, T_camera_root, positions, velocities}");
  const viz::Intrinsics intrinsics = viz::parse_intrinsics(member(request, "intrinsics", "overlay"), "overlay.intrinsics");
  require(intrinsics.width == image_bgr_.cols && intrinsics.height == image_bgr_.rows,
          "overlay.intrinsics: size " + std::to_string(intrinsics.width) + "x" + std::to_string(intrinsics.height) +
              " differs from the camera image's " + std::to_string(image_bgr_.cols) + "x" +
              std::to_string(image_bgr_.rows));
  const Isometry X_camera_root = viz::parse_transform(member(request, "T_camera_root", "overlay"), "overlay.T_camera_root");
  const bool swept = request.contains("swept") && request["swept"].is_boolean() && request["swept"].get<bool>();
  const State state = state_of(request);

  const viz::TessellationOptions tessellation{.segments = 24};
  std::vector<viz::NamedMesh> meshes;
  if (swept) {
    std::lock_guard<std::mutex> lock(ws_mutex_);
    const CycleResult result = run_cycle(model_, state, ws_);
    require(result.error == StateError::None, "overlay: " + describe_error(model_, result));
    meshes = viz::swept_volume_meshes(model_, ws_, tessellation, {.span = 0.25, .alpha = 0.45f});
  } else {
    meshes = viz::body_meshes(model_, state, tessellation, {.span = 0.25, .alpha = 0.45f});
  }
  cv::Mat image = image_bgr_.clone();
  viz::draw_meshes(image, intrinsics, X_camera_root, meshes, {.outline = true});
  std::vector<unsigned char> png;
  require(cv::imencode(".png", image, png), "overlay: PNG encoding failed");
  return png;
}

json ServeApi::labels() const {
  const json empty = {{"intrinsics", viz::intrinsics_to_json(intrinsics_)}, {"labels", json::array()}};
  if (options_.labels.empty() || !std::filesystem::exists(options_.labels)) return empty;
  try {
    return json::parse(read_file(options_.labels, "labels file"));
  } catch (const json::parse_error& e) {
    throw Error(options_.labels + ": malformed JSON: " + e.what());
  }
}

void ServeApi::save_labels(const json& document) const {
  require(!options_.labels.empty(), "labels: the server has no labels file (start it with --labels FILE)");
  require(document.is_object(), "labels: expected a labels document {intrinsics, labels}");
  require_inline_states(document, "labels");
  viz::LabelsContext context;
  context.model = &model_;
  viz::parse_labels(document, context, "labels");  // reject what calibrate would reject
  std::ofstream out(options_.labels);
  require(out.good(), options_.labels + ": cannot write labels file");
  out << document.dump(2) << "\n";
  require(out.good(), options_.labels + ": cannot write labels file");
}

}  // namespace kinsweep::cli
