#include "kinsweep/viz/labels_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "kinsweep/core/error.hpp"
#include "../io/json_values.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/viz/camera_file.hpp"
#include "kinsweep/viz/frame_poses.hpp"

namespace kinsweep::viz {
namespace {

using json = nlohmann::json;

using detail::json_number;

void only_keys(const json& obj, const std::set<std::string>& allowed, const std::string& where) {
  for (const auto& item : obj.items()) {
    if (!allowed.count(item.key())) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw Error(where + ": unknown key '" + item.key() + "' (expected one of: " + list + ")");
    }
  }
}

json read_json(const std::string& path, const char* what) {
  std::ifstream in(path);
  require(in.good(), path + ": cannot open " + what);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers like 1e309
    throw Error(path + ": malformed JSON: " + e.what());
  }
}

// A state given as a path (relative to the labels file) or inline.
State state_of(const json& v, const Model& model, const std::string& base_dir, const std::string& where) {
  if (v.is_string()) {
    std::filesystem::path p = v.get<std::string>();
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    return load_state(p.string(), model);
  }
  require(v.is_object(), where + ": expected a state file path or a state object");
  return parse_state(v, model, where);
}

}  // namespace

Labels parse_labels(const json& doc, const LabelsContext& context, const std::string& source,
                    const std::string& base_dir) {
  require(doc.is_object(), source + ": expected a JSON object");
  only_keys(doc, {"intrinsics", "labels", "frame", "state", "about"}, source);
  require(doc.contains("intrinsics"), source + ": missing 'intrinsics'");
  require(doc.contains("labels"), source + ": missing 'labels'");
  Labels out;
  out.intrinsics = parse_intrinsics(doc["intrinsics"], source + ": intrinsics");
  if (doc.contains("frame")) {
    require(doc["frame"].is_string(), source + ": 'frame' must be a link name");
    out.camera_frame = doc["frame"].get<std::string>();
  }
  if (!context.camera_frame.empty()) out.camera_frame = context.camera_frame;
  const json& labels = doc["labels"];
  require(labels.is_array(), source + ": 'labels' must be an array");

  const Model* model = context.model;
  auto need_model = [&](const std::string& where, const std::string& why) {
    require(model != nullptr, where + ": " + why + " needs the model (--model)");
  };
  int camera_frame = 0;
  if (!out.camera_frame.empty()) {
    need_model(source, "camera frame '" + out.camera_frame + "'");
    camera_frame = model->find_frame(out.camera_frame);
    require(camera_frame >= 0, source + ": camera frame '" + out.camera_frame + "' is not a frame of model '" +
                                   model->name() + "'");
  }

  // Frame poses per configuration: the default one, and one per label that has its own.
  std::optional<std::vector<Isometry>> default_poses;
  auto default_frames = [&]() -> const std::vector<Isometry>& {
    if (!default_poses) {
      if (context.state) {
        default_poses = frame_poses(*model, *context.state);
      } else if (doc.contains("state")) {
        default_poses = frame_poses(*model, state_of(doc["state"], *model, base_dir, source + ": state"));
      } else {
        default_poses = frame_poses(*model, State::null(*model));
      }
    }
    return *default_poses;
  };

  for (std::size_t i = 0; i < labels.size(); ++i) {
    const json& l = labels[i];
    std::string where = source + ": labels[" + std::to_string(i) + "]";
    require(l.is_object(), where + ": expected an object {pixel, point}");
    Correspondence c;
    if (l.contains("name")) {
      require(l["name"].is_string(), where + ".name: expected a string");
      c.name = l["name"].get<std::string>();
      where += " ('" + c.name + "')";
    }
    only_keys(l, {"pixel", "point", "link", "state", "name"}, where);
    require(l.contains("pixel"), where + ": missing 'pixel'");
    require(l.contains("point"), where + ": missing 'point'");
    const json& px = l["pixel"];
    require(px.is_array() && px.size() == 2, where + ".pixel: expected [u, v]");
    c.pixel = {json_number(px[0], where + ".pixel[0]"), json_number(px[1], where + ".pixel[1]")};
    const json& pt = l["point"];
    require(pt.is_array() && pt.size() == 3, where + ".point: expected [x, y, z]");
    const Vec3 p(json_number(pt[0], where + ".point[0]"), json_number(pt[1], where + ".point[1]"),
                 json_number(pt[2], where + ".point[2]"));

    int link = 0;
    if (l.contains("link")) {
      need_model(where, "'link'");
      require(l["link"].is_string(), where + ".link: expected a link name");
      link = model->find_frame(l["link"].get<std::string>());
      require(link >= 0, where + ".link: '" + l["link"].get<std::string>() + "' is not a frame of model '" +
                             model->name() + "'");
    }
    if (l.contains("state")) need_model(where, "'state'");
    if (link == 0 && camera_frame == 0) {
      c.point = p;  // root frame, fixed camera: no configuration involved
    } else {
      std::vector<Isometry> own;
      if (l.contains("state")) own = frame_poses(*model, state_of(l["state"], *model, base_dir, where + ".state"));
      const std::vector<Isometry>& X_root = l.contains("state") ? own : default_frames();
      c.point = X_root[static_cast<std::size_t>(camera_frame)].inverse() * (X_root[static_cast<std::size_t>(link)] * p);
    }
    out.correspondences.push_back(std::move(c));
  }
  return out;
}

Labels load_labels(const std::string& path, const LabelsContext& context) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_labels(read_json(path, "labels file"), context, path, dir.empty() ? "." : dir);
}

}  // namespace kinsweep::viz
