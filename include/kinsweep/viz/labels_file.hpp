// LABELS.json: labelled points for camera calibration (Sec. IV, Fig. 5). Format:
//   {"intrinsics": {...camera_file.hpp...},
//    "frame": "link"?,            // the camera moves with this link (head camera)
//    "state": "STATE.json" | {...}?,  // default configuration of the labels
//    "labels": [{"pixel": [u, v], "point": [x, y, z], "link": "name"?, "state": ...?, "name": "..."?}]}
// `point` is in the root frame, or in `link`'s frame when given. A label's "state" (a path
// relative to the labels file, or an inline STATE.json object) is the configuration the robot
// was in when its image was taken; without one the default state applies.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "kinsweep/monitor/state.hpp"
#include "kinsweep/tree/model.hpp"
#include "kinsweep/viz/camera.hpp"
#include "kinsweep/viz/camera_pose.hpp"

namespace kinsweep::viz {

/// What resolving labels needs beyond the file.
struct LabelsContext {
  const Model* model = nullptr;  ///< needed for link-frame labels, states and attached cameras
  const State* state = nullptr;  ///< default configuration, replaces the file's "state"
  std::string camera_frame;      ///< replaces the file's "frame"; empty: keep the file's
};

/// Labels resolved to the reference frame of the solve.
struct Labels {
  Intrinsics intrinsics;
  /// Empty: fixed camera, correspondences in the root frame. Otherwise the link the camera is
  /// attached to, and each point is in that link's frame at the label's own configuration:
  /// p_frame = X_root_frame(q)^-1 · X_root_link(q) · p_link. For a head camera the image of each
  /// label was taken with the head where q puts it, so the fit gives X_camera_frame whatever
  /// the head did between images.
  std::string camera_frame;
  std::vector<Correspondence> correspondences;
};

/// Parses a labels document; `base_dir` resolves relative state paths. Throws Error naming the
/// label (index and name) and the key: missing or malformed pixel/point, NaN/inf, unknown
/// keys or links, a link, state or camera frame without a model.
Labels parse_labels(const nlohmann::json& doc, const LabelsContext& context, const std::string& source = "labels",
                    const std::string& base_dir = ".");

/// Reads a LABELS.json file; errors name `path`.
Labels load_labels(const std::string& path, const LabelsContext& context = {});

}  // namespace kinsweep::viz
