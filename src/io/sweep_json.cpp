#include "kinsweep/io/sweep_json.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace kinsweep {

nlohmann::json sweep_to_json(const Model& model, const Workspace& ws, const CycleResult& result) {
  return sweep_to_json(model, ws, ws, result);
}

nlohmann::json sweep_to_json(const Model& model, const Workspace& swept, const Workspace& ws, const CycleResult& result) {
  using json = nlohmann::json;
  const auto frames = model.frames();
  json bodies = json::array();
  for (const BodyIndex b : indices<BodyIndex>(model.bodies().size())) {
    const Body& body = model.body(b);
    const auto path = model.body_path(b);
    json volumes = json::array();
    for (int level = 0; level < swept.levels(b) && swept.has_volume(b, level); ++level) {
      const SschView v = swept.volume(b, level);
      json points = json::array();
      for (const Vec3& p : v.points) points.push_back({p.x(), p.y(), p.z()});
      volumes.push_back({{"frame", model.frame(path[static_cast<std::size_t>(level)]).name}, {"radius", v.radius}, {"points", std::move(points)}});
    }
    bodies.push_back({{"name", body.name}, {"link", frames[body.frame].name}, {"volumes", std::move(volumes)}});
  }
  json pairs = json::array();
  const auto model_pairs = model.pairs();
  for (const PairIndex p : indices<PairIndex>(model_pairs.size())) {
    const DistanceResult& d = ws.pairs()[p].distance;
    json entry = {{"a", model.bodies()[model_pairs[p].a].name},
                  {"b", model.bodies()[model_pairs[p].b].name},
                  {"frame", frames[ws.distance_frame(p)].name},
                  {"distance", d.distance}};
    if (!is_exact(d.status)) entry["lower_bound_only"] = true;
    if (const PairResult& pr = ws.pairs()[p]; pr.subdivision_boxes > 0)
      entry["subdivision"] = {{"boxes", pr.subdivision_boxes}, {"depth", pr.subdivision_depth}};
    if (const BodyIndex lifted = ws.pair_lifted_body(p); lifted.is_valid() && !ws.pairs()[p].in_common_frame) {
      // The fixed body swept up into `frame` (docs/realtime.md#lifted-pairs): the volume
      // this pair was checked with in place of that body's own.
      const SschView v = lifted == model_pairs[p].a ? ws.pair_volume_a(p) : ws.pair_volume_b(p);
      json points = json::array();
      for (const Vec3& x : v.points) points.push_back({x.x(), x.y(), x.z()});
      entry["lifted"] = {{"body", model.body(lifted).name},
                         {"radius", v.radius},
                         {"points", std::move(points)}};
      // Checked as pieces (docs/realtime.md#lifted-pieces): the distance is their least.
      if (ws.pairs()[p].lifted_pieces > 0) entry["lifted"]["pieces"] = ws.pairs()[p].lifted_pieces;
    }
    pairs.push_back(std::move(entry));
  }
  return json{{"root", frames[0].name},
              {"safety_distance", model.safety_distance()},
              {"bodies", std::move(bodies)},
              {"pairs", std::move(pairs)},
              {"stop", result.verdict == Verdict::Stop},
              {"pairs_subdivided", result.pairs_subdivided},
              {"subdivision_boxes", result.subdivision_boxes}};
}

void add_jacobians_to_json(nlohmann::json& doc, const Model& model, const JacobianWorkspace& jws) {
  using json = nlohmann::json;
  const std::vector<std::string> names = configuration_names(model);
  json& pairs = doc.at("pairs");
  for (const PairIndex p : indices<PairIndex>(model.pairs().size())) {
    const PairJacobian& r = jws.pairs()[p];
    json& entry = pairs.at(p);
    entry["static_distance"] = std::isfinite(r.distance) ? json(r.distance) : json(nullptr);
    entry["jacobian_status"] = to_string(r.status);
    if (r.status != JacobianStatus::Defined) {
      entry["jacobian"] = nullptr;
      continue;
    }
    json gradient = json::object();
    const auto g = jws.gradient(p);
    for (std::size_t k = 0; k < names.size(); ++k)
      if (jws.moves(p, k)) gradient[names[k]] = g[k];
    entry["jacobian"] = std::move(gradient);
  }
}

void add_swept_jacobians_to_json(nlohmann::json& doc, const Model& model, const SweptJacobianWorkspace& sjws) {
  using json = nlohmann::json;
  json& pairs = doc.at("pairs");
  std::vector<char> on_path(model.inputs().size());
  for (const PairIndex p : indices<PairIndex>(model.pairs().size())) {
    const SweptPairJacobian& r = sjws.pairs()[p];
    json& entry = pairs.at(p);
    entry["swept_jacobian_status"] = to_string(r.status);
    entry["swept_distance_is_cycle"] = r.is_cycle_distance;
    if (r.status != JacobianStatus::Defined) {
      entry["swept_jacobian"] = nullptr;
      continue;
    }
    const BodyPair& pair = model.pairs()[p];
    std::fill(on_path.begin(), on_path.end(), 0);
    for (const BodyIndex body : {pair.a, pair.b})
      for (int l = 0; l < model.path_level(body, pair.frame); ++l) {
        const Joint& joint = model.joint(model.path_joint(body, l));
        if (joint.op && joint.input.is_valid()) on_path[static_cast<std::size_t>(joint.input.index())] = 1;
      }
    json position = json::object(), velocity = json::object();
    for (std::size_t i = 0; i < on_path.size(); ++i)
      if (on_path[i] && model.inputs()[i].kind == InputKind::OneDof) {
        position[model.inputs()[i].name] = sjws.d_position(p)[i];
        velocity[model.inputs()[i].name] = sjws.d_velocity(p)[i];
      }
    entry["swept_jacobian"] = {{"position", std::move(position)}, {"velocity", std::move(velocity)}};
  }
}

nlohmann::json environment_to_json(const Model& model, const SensedWorld& world, const SensedWorkspace& sws,
                                   int sensor) {
  using json = nlohmann::json;
  const auto frames = model.frames();
  const SensorSpec& spec = world.spec(sensor);
  const SensedResult& r = sws.result();
  const CloudSnapshot* snap = sws.snapshot(sensor);
  const auto number = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  const auto vec = [](const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); };
  json pairs = json::array();
  double inflation = 0.0;
  for (const SensedPair& p : sws.pairs()) {
    if (p.sensor != sensor) continue;
    inflation = std::max(inflation, p.inflation);
    json entry = {{"body", model.body(p.body).name},
                  {"frame", frames[static_cast<std::size_t>(p.frame)].name},
                  {"distance", number(p.distance.distance)},
                  {"lower_bound_only", !p.distance.exact}};
    if (p.distance.cell >= 0) {
      entry["witness_body"] = vec(p.distance.witness_body);
      entry["witness_cloud"] = vec(p.distance.witness_cloud);
    }
    pairs.push_back(std::move(entry));
  }
  bool stop = false;
  for (const SensedPair& p : sws.pairs())
    if (p.sensor == sensor && !(p.distance.distance > model.safety_distance())) stop = true;
  const CloudFilterStats stats = snap ? snap->stats : CloudFilterStats{};
  json out = {{"sensor", spec.name},
              {"frame", frames[static_cast<std::size_t>(world.attached_frame(sensor))].name},
              {"check_frame", frames[static_cast<std::size_t>(world.check_frame(sensor))].name},
              {"points_in", stats.points_in},
              {"points_used", stats.points_used},
              {"non_finite", stats.non_finite},
              {"outside_region", stats.outside_region},
              {"ground", stats.ground},
              {"self_filtered", stats.self_filtered},
              {"cells", snap ? snap->cloud.cells().size() : 0},
              {"point_radius", spec.cells.point_radius},
              {"resolution", spec.cells.resolution},
              {"tightness", snap ? snap->cloud.tightness() : 0.0},
              {"capture_inflation", snap ? snap->capture_inflation : 0.0},
              {"inflation", inflation},
              {"stop_time", r.stop_time},
              {"stop", stop || (r.error != SensedError::None && r.error_sensor == sensor)},
              {"pairs", std::move(pairs)}};
  if (r.error != SensedError::None && (r.error_sensor == sensor || r.error_sensor < 0))
    out["error"] = describe_error(model, world, r);
  return out;
}

}  // namespace kinsweep
