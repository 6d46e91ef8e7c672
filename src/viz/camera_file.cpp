#include "kinsweep/viz/camera_file.hpp"

#include <cmath>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "kinsweep/core/error.hpp"
#include "../io/json_values.hpp"

namespace kinsweep::viz {
namespace {

using json = nlohmann::json;

using detail::json_number;

int positive_int(const json& v, const std::string& where) {
  const double x = json_number(v, where);
  require(x == std::floor(x) && x > 0 && x < 1e9, where + ": expected a positive integer, got " + v.dump());
  return static_cast<int>(x);
}

void only_keys(const json& obj, const std::set<std::string>& allowed, const std::string& where) {
  for (const auto& item : obj.items()) {
    if (!allowed.count(item.key())) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw Error(where + ": unknown key '" + item.key() + "' (expected one of: " + list + ")");
    }
  }
}

const json& field(const json& obj, const char* key, const std::string& where) {
  require(obj.contains(key), where + ": missing '" + key + "'");
  return obj[key];
}

}  // namespace

Intrinsics parse_intrinsics(const json& doc, const std::string& source) {
  require(doc.is_object(), source + ": expected an object {fx, fy, cx, cy, width, height}");
  only_keys(doc, {"fx", "fy", "cx", "cy", "width", "height", "distortion"}, source);
  Intrinsics in;
  in.fx = json_number(field(doc, "fx", source), source + ".fx");
  in.fy = json_number(field(doc, "fy", source), source + ".fy");
  in.cx = json_number(field(doc, "cx", source), source + ".cx");
  in.cy = json_number(field(doc, "cy", source), source + ".cy");
  in.width = positive_int(field(doc, "width", source), source + ".width");
  in.height = positive_int(field(doc, "height", source), source + ".height");
  if (doc.contains("distortion")) {
    const json& d = doc["distortion"];
    require(d.is_array() && d.size() <= 5,
            source + ".distortion: expected [k1, k2, p1, p2, k3] (up to 5 numbers)");
    for (std::size_t i = 0; i < d.size(); ++i)
      in.distortion[i] = json_number(d[i], source + ".distortion[" + std::to_string(i) + "]");
  }
  validate(in, source);
  return in;
}

json intrinsics_to_json(const Intrinsics& in) {
  json j = {{"fx", in.fx}, {"fy", in.fy}, {"cx", in.cx}, {"cy", in.cy}, {"width", in.width}, {"height", in.height}};
  bool any = false;
  for (double d : in.distortion) any = any || d != 0.0;
  if (any) j["distortion"] = in.distortion;
  return j;
}

Isometry parse_transform(const json& doc, const std::string& source) {
  require(doc.is_array() && doc.size() == 4, source + ": expected a 4x4 matrix [[...], [...], [...], [0, 0, 0, 1]]");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const json& row = doc[static_cast<std::size_t>(r)];
    require(row.is_array() && row.size() == 4, source + "[" + std::to_string(r) + "]: expected a row of 4 numbers");
    for (int c = 0; c < 4; ++c)
      m(r, c) = json_number(row[static_cast<std::size_t>(c)], source + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
  }
  require((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() < 1e-9,
          source + ": last row must be [0, 0, 0, 1]");
  const Mat3 R = m.topLeftCorner<3, 3>();
  const double orth = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
  require(orth < 1e-6 && R.determinant() > 0,
          source + ": rotation part is not a proper rotation (R^T R != I or det(R) < 0)");
  Isometry X = Isometry::Identity();
  // Re-orthonormalise: printed matrices carry ~1e-9 rounding that composes badly.
  X.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  X.translation() = m.topRightCorner<3, 1>();
  return X;
}

json transform_to_json(const Isometry& X) {
  const Eigen::Matrix4d m = X.matrix();
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

Camera parse_camera(const json& doc, const std::string& source) {
  require(doc.is_object(), source + ": expected a JSON object");
  Camera cam;
  cam.intrinsics = parse_intrinsics(field(doc, "intrinsics", source), source + ": intrinsics");
  const bool fixed = doc.contains("T_camera_root");
  const bool attached = doc.contains("frame") || doc.contains("T_camera_frame");
  require(fixed != attached, source + ": give either 'T_camera_root' or 'frame' + 'T_camera_frame'");
  if (fixed) {
    cam.X_camera_root = parse_transform(doc["T_camera_root"], source + ": T_camera_root");
  } else {
    const json& frame = field(doc, "frame", source);
    require(frame.is_string() && !frame.get<std::string>().empty(), source + ": 'frame' must be a link name");
    cam.attached_frame = frame.get<std::string>();
    cam.X_camera_frame = parse_transform(field(doc, "T_camera_frame", source), source + ": T_camera_frame");
  }
  // The calibrate output carries its quality figures alongside; they are not part of the camera.
  return cam;
}

json camera_to_json(const Camera& cam) {
  json j;
  j["intrinsics"] = intrinsics_to_json(cam.intrinsics);
  if (cam.attached_frame.empty()) {
    j["T_camera_root"] = transform_to_json(cam.X_camera_root);
  } else {
    j["frame"] = cam.attached_frame;
    j["T_camera_frame"] = transform_to_json(cam.X_camera_frame);
  }
  return j;
}

Camera load_camera(const std::string& path) {
  std::ifstream in(path);
  require(in.good(), path + ": cannot open camera file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e309
    throw Error(path + ": malformed JSON: " + e.what());
  }
  return parse_camera(doc, path);
}

void save_camera(const std::string& path, const Camera& camera) {
  std::ofstream out(path);
  require(out.good(), path + ": cannot write camera file");
  out << camera_to_json(camera).dump(2) << "\n";
  require(out.good(), path + ": write failed");
}

}  // namespace kinsweep::viz
