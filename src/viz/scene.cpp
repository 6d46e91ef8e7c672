// The meshes viewers draw for one monitor cycle: swept volumes or bodies, coloured by distance.
#include "kinsweep/viz/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/viz/frame_poses.hpp"

namespace kinsweep::viz {
namespace {

/// Lowers nearest[a] and nearest[b] to d.
void note_pair(std::vector<double>& nearest, const BodyPair& pair, double d) {
  for (int body : {pair.a, pair.b}) {
    double& n = nearest[static_cast<std::size_t>(body)];
    n = std::min(n, d);
  }
}

}  // namespace

std::array<float, 4> distance_colour(double d, double safety_distance, const DistanceColours& colours) {
  // t = 0 red (1,0,0), t = 1/2 yellow (1,1,0), t = 1 green (0,1,0). NaN counts as red.
  double t = colours.span > 0 ? (d - safety_distance) / colours.span : (d > safety_distance ? 1.0 : 0.0);
  t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, 1.0);
  const auto red = static_cast<float>(std::min(1.0, 2.0 * (1.0 - t)));
  const auto green = static_cast<float>(std::min(1.0, 2.0 * t));
  return {red, green, 0.0f, colours.alpha};
}

std::vector<double> nearest_distances(const Model& model, const Workspace& ws) {
  std::vector<double> nearest(model.bodies().size(), std::numeric_limits<double>::infinity());
  const auto pairs = model.pairs();
  const auto results = ws.pairs();
  for (std::size_t k = 0; k < pairs.size() && k < results.size(); ++k)
    note_pair(nearest, pairs[k], results[k].distance.distance);
  return nearest;
}

std::vector<NamedMesh> swept_volume_meshes(const Model& model, const Workspace& ws,
                                           const TessellationOptions& tessellation, const DistanceColours& colours) {
  const std::vector<double> nearest = nearest_distances(model, ws);
  std::vector<NamedMesh> meshes;
  meshes.reserve(model.bodies().size());
  for (const BodyIndex body : indices<BodyIndex>(model.bodies().size())) {
    NamedMesh m;
    m.name = model.body(body).name;
    m.mesh = tessellate(ws.volume(body, ws.levels(body) - 1), tessellation);
    m.rgba = distance_colour(nearest[body.index()], model.safety_distance(), colours);
    meshes.push_back(std::move(m));
  }
  return meshes;
}

std::vector<NamedMesh> body_meshes(const Model& model, const State& state, const TessellationOptions& tessellation,
                                   const DistanceColours& colours) {
  const std::vector<Isometry> X_root_frame = frame_poses(model, state);
  const auto bodies = model.bodies();
  std::vector<Ssch> shapes_root;
  shapes_root.reserve(bodies.size());
  for (const Body& body : bodies)
    shapes_root.push_back(transformed(X_root_frame[static_cast<std::size_t>(body.frame)], body.shape));

  std::vector<double> nearest(bodies.size(), std::numeric_limits<double>::infinity());
  for (const BodyPair& pair : model.pairs()) {
    const DistanceResult d = ssch_distance(shapes_root[static_cast<std::size_t>(pair.a)].view(),
                                           shapes_root[static_cast<std::size_t>(pair.b)].view());
    note_pair(nearest, pair, d.distance);  // a certified lower bound if GJK stopped early
  }

  std::vector<NamedMesh> meshes;
  meshes.reserve(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    NamedMesh m;
    m.name = bodies[b].name;
    // Tessellated in the body's frame and moved: the mesh is rigidly the body's.
    m.mesh = transformed(X_root_frame[static_cast<std::size_t>(bodies[b].frame)],
                         tessellate(bodies[b].shape.view(), tessellation));
    m.rgba = distance_colour(nearest[b], model.safety_distance(), colours);
    meshes.push_back(std::move(m));
  }
  return meshes;
}

}  // namespace kinsweep::viz
