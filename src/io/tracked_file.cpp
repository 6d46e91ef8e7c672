#include "kinsweep/io/tracked_file.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include "json_values.hpp"
#include "kinsweep/core/error.hpp"

namespace kinsweep {
namespace {

using nlohmann::json;
using detail::json_number;

Vec3 json_vec3(const json& v, const std::string& where) {
  require(v.is_array() && v.size() == 3, where + ": expected [x, y, z]");
  return Vec3(json_number(v[0], where + "[0]"), json_number(v[1], where + "[1]"), json_number(v[2], where + "[2]"));
}

}  // namespace

TrackedFile load_tracked_file(const std::string& path) {
  std::ifstream in(path);
  require(in.good(), path + ": cannot open");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(path + ": invalid JSON: " + e.what());
  }
  require(doc.is_object(), path + ": expected an object with \"objects\"");
  TrackedFile file;
  if (doc.contains("age")) {
    file.age = json_number(doc["age"], path + ": age");
    require(file.age >= 0.0, path + ": age must be >= 0");
  }
  require(doc.contains("objects") && doc["objects"].is_array(), path + ": \"objects\" must be an array");
  for (std::size_t i = 0; i < doc["objects"].size(); ++i) {
    const json& o = doc["objects"][i];
    const std::string where = path + ": objects[" + std::to_string(i) + "]";
    require(o.is_object(), where + ": expected an object");
    TrackedObject t;
    t.name = o.contains("name") && o["name"].is_string() ? o["name"].get<std::string>() : "object " + std::to_string(i);
    require(o.contains("points") && o["points"].is_array() && !o["points"].empty(), where + ".points: expected [[x, y, z], ...]");
    for (std::size_t k = 0; k < o["points"].size(); ++k)
      t.shape.points.push_back(json_vec3(o["points"][k], where + ".points[" + std::to_string(k) + "]"));
    if (o.contains("radius")) t.shape.radius = json_number(o["radius"], where + ".radius");
    if (o.contains("velocity")) t.velocity = json_vec3(o["velocity"], where + ".velocity");
    if (o.contains("velocity_error")) t.velocity_error = json_number(o["velocity_error"], where + ".velocity_error");
    try {
      validate_tracked(t);
    } catch (const Error& e) {
      throw Error(where + ": " + e.what());
    }
    file.objects.push_back(std::move(t));
  }
  return file;
}

}  // namespace kinsweep
