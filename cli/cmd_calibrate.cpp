// `kinsweep calibrate`: the camera pose from labelled points (Sec. IV of the paper, Fig. 5).
// The --json output (and --out) is itself a camera file (kinsweep/viz/camera_file.hpp) with the
// fit's quality figures alongside. Format and method: docs/ar-validation.md.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "common.hpp"
#include "registry.hpp"
#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/viz/camera_file.hpp"
#include "kinsweep/viz/camera_pose.hpp"
#include "kinsweep/viz/labels_file.hpp"

namespace kinsweep::cli {
namespace {

using json = nlohmann::json;

struct CalibrateCommand {
  std::string labels, model, state, camera_frame, out;
  bool json = false;
  viz::CalibrateOptions fit;
};

json to_json(const viz::Labels& labels, const viz::CameraPose& pose) {
  viz::Camera camera;
  camera.intrinsics = labels.intrinsics;
  if (labels.camera_frame.empty()) {
    camera.X_camera_root = pose.X_camera_ref;
  } else {
    camera.attached_frame = labels.camera_frame;
    camera.X_camera_frame = pose.X_camera_ref;
  }
  json j = viz::camera_to_json(camera);
  j["rms_px"] = pose.rms_px;
  j["labels"] = labels.correspondences.size();
  j["inliers"] = pose.inlier_count;
  const Vec3 c = pose.X_camera_ref.inverse().translation();
  j["camera_position_m"] = {c.x(), c.y(), c.z()};
  j["std_position_m"] = {pose.std_position_m.x(), pose.std_position_m.y(), pose.std_position_m.z()};
  const Vec3 deg = pose.std_rotation_rad * (180.0 / M_PI);
  j["std_rotation_deg"] = {deg.x(), deg.y(), deg.z()};
  json cov = json::array();
  for (int r = 0; r < 6; ++r) {
    json row = json::array();
    for (int k = 0; k < 6; ++k) row.push_back(pose.covariance(r, k));
    cov.push_back(row);
  }
  j["covariance"] = cov;
  j["covariance_order"] = "rotation about camera x, y, z [rad]; camera position x, y, z [m]";
  j["condition_number"] = pose.condition_number;
  j["residuals_px"] = pose.residuals_px;
  json outliers = json::array();
  for (std::size_t i = 0; i < pose.inliers.size(); ++i)
    if (!pose.inliers[i]) outliers.push_back(i);
  j["outliers"] = outliers;
  j["warnings"] = pose.warnings;
  return j;
}

void print_text(const viz::Labels& labels, const viz::CameraPose& pose) {
  const auto& ls = labels.correspondences;
  const std::string ref = labels.camera_frame.empty() ? "root" : labels.camera_frame;
  std::printf("%zu labels, %d inliers, rms %.3f px\n", ls.size(), pose.inlier_count, pose.rms_px);
  const Eigen::Matrix4d m = pose.X_camera_ref.matrix();
  std::printf("T_camera_%s:\n", labels.camera_frame.empty() ? "root" : "frame");
  for (int r = 0; r < 4; ++r) std::printf("  [% .6f % .6f % .6f % .6f]\n", m(r, 0), m(r, 1), m(r, 2), m(r, 3));
  const Vec3 c = pose.X_camera_ref.inverse().translation();
  std::printf("camera centre in %s: [%.4f, %.4f, %.4f] m\n", ref.c_str(), c.x(), c.y(), c.z());
  const Vec3& sp = pose.std_position_m;
  const Vec3 sr = pose.std_rotation_rad * (180.0 / M_PI);
  std::printf("std position (%s axes): [%.4f, %.4f, %.4f] m\n", ref.c_str(), sp.x(), sp.y(), sp.z());
  std::printf("std rotation (camera axes): [%.4f, %.4f, %.4f] deg\n", sr.x(), sr.y(), sr.z());
  std::printf("\n  #  residual px  label\n");
  for (std::size_t i = 0; i < ls.size(); ++i)
    std::printf("%3zu  %11.3f  %s%s\n", i, pose.residuals_px[i], ls[i].name.c_str(), pose.inliers[i] ? "" : "  (outlier)");
  for (const std::string& w : pose.warnings) std::printf("warning: %s\n", w.c_str());
}

int run_calibrate(const CalibrateCommand& o) {
  std::optional<Model> model;
  std::optional<State> state;
  if (!o.model.empty()) model = load_model(o.model);
  if (!o.state.empty()) {
    require(model.has_value(), "--state '" + o.state + "' needs --model");
    state = load_state(o.state, *model);
  }
  viz::LabelsContext context;
  context.model = model ? &*model : nullptr;
  context.state = state ? &*state : nullptr;
  context.camera_frame = o.camera_frame;
  const viz::Labels labels = viz::load_labels(o.labels, context);
  const viz::CameraPose pose = viz::calibrate(labels.intrinsics, labels.correspondences, o.fit);
  const json result = to_json(labels, pose);
  if (!o.out.empty()) {
    std::ofstream out(o.out);
    require(out.good(), "--out '" + o.out + "': cannot write");
    out << result.dump(2) << "\n";
  }
  if (o.json) {
    std::cout << result.dump() << "\n";
  } else {
    print_text(labels, pose);
  }
  for (const std::string& w : pose.warnings)
    if (o.json) std::cerr << "kinsweep: warning: " << w << "\n";
  return kSafe;
}

const RegisterCommand register_calibrate{[](CLI::App& app) -> std::pair<CLI::App*, CommandRunner> {
  auto o = std::make_shared<CalibrateCommand>();
  CLI::App* sub = app.add_subcommand(
      "calibrate", "Camera pose from labelled points: LABELS.json (pixels and model points) to a camera file");
  sub->add_option("labels", o->labels, "LABELS.json (docs/ar-validation.md)")->required();
  sub->add_flag("--json", o->json, "Print the result as JSON (a valid camera file)");
  sub->add_option("--model", o->model, "Robot model (.urdf or .yaml): for labels in link frames, states, --camera-frame");
  sub->add_option("--state", o->state, "STATE.json: the configuration of labels without their own state");
  sub->add_flag("--ransac", o->fit.ransac, "Robust fit: reject mislabelled points (needs >= 6 labels)");
  sub->add_option("--ransac-threshold", o->fit.ransac_threshold_px, "RANSAC inlier threshold [px] (default 8)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--camera-frame", o->camera_frame,
                  "The camera moves with this link (head camera): fit T_camera_frame instead of T_camera_root");
  sub->add_option("--out", o->out, "Also write the result (a camera file) here");
  return {sub, [o] { return run_calibrate(*o); }};
}};

}  // namespace
}  // namespace kinsweep::cli
