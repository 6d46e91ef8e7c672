// CAMERA.json: a camera's intrinsics and pose. Format:
//   {"intrinsics": {"fx", "fy", "cx", "cy", "width", "height", "distortion": [k1,k2,p1,p2,k3]?},
//    "T_camera_root": [[4x4]],                       // camera fixed in the root frame, or
//    "frame": "link", "T_camera_frame": [[4x4]]}     // camera moving with a link (head camera)
// T_camera_root maps root-frame coordinates to camera (OpenCV) coordinates. The output of
// `kinsweep calibrate --json` is itself a camera file.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "kinsweep/viz/camera.hpp"

namespace kinsweep::viz {

/// Parses {"fx", "fy", "cx", "cy", "width", "height", "distortion"?}. Throws Error naming the
/// field and `source` on missing or non-numeric fields, NaN/inf, fx/fy <= 0, width/height <= 0.
Intrinsics parse_intrinsics(const nlohmann::json& doc, const std::string& source = "intrinsics");
nlohmann::json intrinsics_to_json(const Intrinsics& intrinsics);

/// Parses a 4x4 rigid transform [[r r r t] x3, [0 0 0 1]]. Throws Error naming `source` when the
/// matrix is not 4x4, not finite, its rotation is not orthonormal (tolerance 1e-6, det +1) or its
/// last row is not [0 0 0 1].
Isometry parse_transform(const nlohmann::json& doc, const std::string& source);
nlohmann::json transform_to_json(const Isometry& X);

/// Parses a camera document. Exactly one of "T_camera_root" or "frame" + "T_camera_frame".
Camera parse_camera(const nlohmann::json& doc, const std::string& source = "camera");
nlohmann::json camera_to_json(const Camera& camera);

/// Reads a CAMERA.json file; errors name `path`.
Camera load_camera(const std::string& path);
/// Writes camera_to_json(camera), indented. Throws Error if the file cannot be written.
void save_camera(const std::string& path, const Camera& camera);

}  // namespace kinsweep::viz
