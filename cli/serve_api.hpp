// The JSON API of `kinsweep serve` (docs/web.md), apart from HTTP: each call takes a parsed
// request and returns the reply, and throws kinsweep::Error naming the bad field for a
// malformed request (the server answers 400 with that message).
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "cloud_view.hpp"
#include "kinsweep/monitor/monitor.hpp"
#include "kinsweep/viz/camera.hpp"

namespace kinsweep::cli {

struct ServeOptions {
  std::string image;   ///< camera image to label (PNG or JPEG); empty: none
  std::string camera;  ///< CAMERA.json: intrinsics (and a starting pose); empty: a guess from the image
  std::string labels;  ///< LABELS.json read by GET and written by POST /api/labels; empty: none
  int segments = 12;   ///< tessellation of the meshes sent to the page
  CloudViewOptions cloud;  ///< a sensed cloud shown with the volumes; its sensor defaults to `camera`
  std::size_t max_cloud_points = 100000;  ///< the page gets at most this many (viz::subsample)
  std::map<std::string, double> home;     ///< the model file's home posture: where the sliders start
};

class ServeApi {
 public:
  /// Reads the image and camera files. Throws Error naming the file when one cannot be read,
  /// or when the image size differs from the camera's intrinsics.
  ServeApi(Model model, ServeOptions options);

  /// GET /api/model: inputs with kinds and limits, bodies, root, the image size and the camera.
  nlohmann::json model_info() const;

  /// POST /api/sweep {positions, velocities}: one monitor cycle; glTF of the swept volumes and
  /// of the bodies at the configuration, every pair distance, the nearest pairs with witness
  /// points in the root frame, and the verdict.
  nlohmann::json sweep(const nlohmann::json& request);

  /// POST /api/calibrate: a LABELS.json document (inline state only) -> the fitted pose.
  nlohmann::json calibrate(const nlohmann::json& request) const;

  /// POST /api/overlay {intrinsics, T_camera_root, positions, velocities, swept?}: PNG of the
  /// bodies (and swept volumes) drawn on the camera image.
  std::vector<unsigned char> overlay_png(const nlohmann::json& request);

  /// GET /api/cloud: the shown cloud points, root frame, float32 x y z each, little-endian.
  std::string cloud_bytes() const;
  bool has_cloud() const { return cloud_.has_value(); }

  bool has_image() const { return !image_bytes_.empty(); }
  const std::string& image_bytes() const { return image_bytes_; }
  const std::string& image_mime() const { return image_mime_; }

  /// GET /api/labels: the labels file, or an empty document when there is none yet.
  nlohmann::json labels() const;
  /// POST /api/labels: checks the document as calibrate would and writes the labels file.
  void save_labels(const nlohmann::json& document) const;

 private:
  State state_of(const nlohmann::json& request) const;

  Model model_;
  ServeOptions options_;
  Workspace ws_;
  std::mutex ws_mutex_;  // the server answers on several threads; one workspace
  std::string image_bytes_, image_mime_;
  cv::Mat image_bgr_;
  std::optional<viz::Camera> camera_;
  viz::Intrinsics intrinsics_;  // the camera's, or a guess from the image size
  std::optional<CloudView> cloud_;
  std::vector<Vec3> cloud_shown_;  // subsampled for the page
};

}  // namespace kinsweep::cli
