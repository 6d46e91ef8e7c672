// Where a ray first meets a surface: picking a 3D point by clicking a pixel of a view
// (camera calibration labels, Fig. 5 of the paper).
#pragma once

#include <limits>
#include <span>

#include "kinsweep/geometry/ssch.hpp"
#include "kinsweep/viz/camera.hpp"
#include "kinsweep/viz/triangle_mesh.hpp"

namespace kinsweep::viz {

struct RayHit {
  bool hit = false;
  double distance = std::numeric_limits<double>::infinity();  ///< along the unit ray [m]
  Vec3 point = Vec3::Zero();                                  ///< in the ray's frame
  int triangle = -1;  ///< hit triangle (mesh casts), -1 otherwise
  int object = -1;    ///< index of the hit mesh / volume in the span casts
};

/// First hit of the ray with the mesh's triangles (Möller–Trumbore, both faces), at a distance
/// in (0, max_distance]. `ray.direction_root` must be unit length; mesh and ray in one frame.
RayHit raycast(const Ray& ray, const TriangleMesh& mesh,
               double max_distance = std::numeric_limits<double>::infinity());

/// Nearest hit over several meshes; RayHit::object is the mesh index.
RayHit raycast(const Ray& ray, std::span<const NamedMesh> meshes,
               double max_distance = std::numeric_limits<double>::infinity());

/// First point of the ray on the exact SSCH surface, by sphere tracing: step by the exact
/// point–SSCH distance (GJK) until it is below `tolerance` [m]. A ray starting inside hits at 0.
/// Grazing rays converge slowly; after max_steps without reaching the surface it is a miss.
RayHit raycast(const Ray& ray, SschView volume, double max_distance = std::numeric_limits<double>::infinity(),
               double tolerance = 1e-7, int max_steps = 1000);

/// Nearest hit over several SSCHs (all in the ray's frame); RayHit::object is the index.
RayHit raycast(const Ray& ray, std::span<const Ssch> volumes,
               double max_distance = std::numeric_limits<double>::infinity(), double tolerance = 1e-7);

}  // namespace kinsweep::viz
