#include "kinsweep/io/state_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "kinsweep/core/error.hpp"
#include "json_values.hpp"

namespace kinsweep {
namespace {

using json = nlohmann::json;

using detail::json_number;

Interval interval(const json& v, const std::string& where) {
  require(v.is_array() && v.size() == 2, where + ": expected [lo, hi]");
  const Interval i{json_number(v[0], where + "[0]"), json_number(v[1], where + "[1]")};
  require(i.lo <= i.hi, where + ": inverted interval [" + std::to_string(i.lo) + ", " + std::to_string(i.hi) + "]");
  return i;
}

Vec3 vec3(const json& v, const std::string& where) {
  require(v.is_array() && v.size() == 3, where + ": expected [x, y, z]");
  return {json_number(v[0], where + "[0]"), json_number(v[1], where + "[1]"), json_number(v[2], where + "[2]")};
}

void only_keys(const json& obj, const std::set<std::string>& allowed, const std::string& where) {
  for (const auto& [key, value] : obj.items()) {
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
      throw Error(where + ": unknown key '" + key + "' (expected one of: " + list + ")");
    }
  }
}

}  // namespace

State parse_state(const json& doc, const Model& model, const std::string& source) {
  require(doc.is_object(), source + ": expected a JSON object");
  only_keys(doc, {"joints", "about"}, source);
  State state = State::null(model);
  if (!doc.contains("joints")) return state;
  const json& joints = doc["joints"];
  require(joints.is_object(), source + ": 'joints' must be an object");
  for (const auto& [name, spec] : joints.items()) {
    const std::string where = source + ": joint '" + name + "'";
    const auto i = model.find_input(name);
    if (i < 0) {
      const auto j = model.find_joint(name);
      require(j < 0, where + ": is a mimic or internal joint; set its master instead");
      throw Error(where + ": unknown joint");
    }
    require(spec.is_object(), where + ": expected an object");
    InputState& s = state.inputs[static_cast<std::size_t>(i)];
    const Input& input = model.input(i);
    if (input.kind == InputKind::OneDof) {
      only_keys(spec, {"interval", "position", "velocity"}, where);
      if (spec.contains("interval")) {
        require(!spec.contains("position") && !spec.contains("velocity"),
                where + ": give either 'interval' or 'position'/'velocity', not both");
        s.mode = InputState::Mode::Interval;
        s.interval = interval(spec["interval"], where + ".interval");
      } else if (spec.contains("position") || spec.contains("velocity")) {
        s.mode = InputState::Mode::PositionVelocity;
        if (spec.contains("position")) s.position = json_number(spec["position"], where + ".position");
        if (spec.contains("velocity")) s.velocity = json_number(spec["velocity"], where + ".velocity");
      }
      continue;
    }
    s.mode = InputState::Mode::Pose;
    if (input.kind == InputKind::Planar) {
      only_keys(spec, {"pose", "position_error", "angle_error", "s", "alpha", "phi", "velocity"}, where);
      if (spec.contains("pose")) {
        const Vec3 pose = vec3(spec["pose"], where + ".pose");
        s.xyz = {pose.x(), pose.y(), 0.0};
        s.rpy = {0.0, 0.0, pose.z()};
      }
      if (spec.contains("velocity")) {
        require(!spec.contains("s") && !spec.contains("alpha"),
                where + ": give either 's'/'alpha' or 'velocity', not both");
        const json& v = spec["velocity"];
        require(v.is_array() && v.size() == 2, where + ".velocity: expected [v, omega]");
        s.from_velocity = true;
        s.linear_velocity = json_number(v[0], where + ".velocity[0]");
        s.angular_velocity = json_number(v[1], where + ".velocity[1]");
      }
      if (spec.contains("s")) s.s = interval(spec["s"], where + ".s");
      if (spec.contains("alpha")) s.alpha = interval(spec["alpha"], where + ".alpha");
      if (spec.contains("phi")) {
        const json& phi = spec["phi"];
        if (phi.is_array()) {
          s.phi = interval(phi, where + ".phi");
        } else {
          const double f = json_number(phi, where + ".phi");
          s.phi = {f, f};
        }
      }
    } else {
      only_keys(spec, {"xyz", "rpy", "position_error", "angle_error"}, where);
      if (spec.contains("xyz")) s.xyz = vec3(spec["xyz"], where + ".xyz");
      if (spec.contains("rpy")) s.rpy = vec3(spec["rpy"], where + ".rpy");
    }
    if (spec.contains("position_error")) {
      s.position_error = json_number(spec["position_error"], where + ".position_error");
      require(s.position_error >= 0, where + ".position_error: must be >= 0");
    }
    if (spec.contains("angle_error")) {
      s.angle_error = json_number(spec["angle_error"], where + ".angle_error");
      require(s.angle_error >= 0, where + ".angle_error: must be >= 0");
    }
  }
  return state;
}

State load_state(const std::string& path, const Model& model) {
  std::ifstream in(path);
  require(in.good(), "state file '" + path + "': cannot open");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw Error("state file '" + path + "': malformed JSON: " + e.what());
  }
  return parse_state(doc, model, "state file '" + path + "'");
}

}  // namespace kinsweep
