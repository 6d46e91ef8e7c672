#include "kinsweep/viz/raycast.hpp"

#include <algorithm>
#include <cmath>

#include "kinsweep/distance/ssch_distance.hpp"

namespace kinsweep::viz {

RayHit raycast(const Ray& ray, const TriangleMesh& mesh, double max_distance) {
  // Möller & Trumbore, "Fast, minimum storage ray-triangle intersection", JGT 1997.
  RayHit best;
  const Vec3& o = ray.origin_root;
  const Vec3& d = ray.direction_root;
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const auto& tri = mesh.triangles[k];
    const Vec3& v0 = mesh.vertices[tri[0]];
    const Vec3 e1 = mesh.vertices[tri[1]] - v0, e2 = mesh.vertices[tri[2]] - v0;
    const Vec3 p = d.cross(e2);
    const double det = e1.dot(p);
    // Relative test: a degenerate (zero-area) or edge-on triangle cannot be hit.
    if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm()) continue;
    const double inv = 1.0 / det;
    const Vec3 s = o - v0;
    const double u = s.dot(p) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const Vec3 q = s.cross(e1);
    const double v = d.dot(q) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = e2.dot(q) * inv;
    if (t <= 0.0 || t > max_distance || t >= best.distance) continue;
    best.hit = true;
    best.distance = t;
    best.triangle = static_cast<int>(k);
  }
  if (best.hit) best.point = o + best.distance * d;
  return best;
}

RayHit raycast(const Ray& ray, std::span<const NamedMesh> meshes, double max_distance) {
  RayHit best;
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    RayHit h = raycast(ray, meshes[i].mesh, std::min(max_distance, best.distance));
    if (h.hit && h.distance < best.distance) {
      best = h;
      best.object = static_cast<int>(i);
    }
  }
  return best;
}

namespace {

// A sphere containing the SSCH (centroid of the points, farthest point plus radius).
void bounding_sphere_of(SschView v, Vec3& c, double& R) {
  c = Vec3::Zero();
  for (const Vec3& p : v.points) c += p;
  c /= static_cast<double>(v.points.size());
  R = 0.0;
  for (const Vec3& p : v.points) R = std::max(R, (p - c).norm());
  R += v.radius;
}

// [t_in, t_out] of the ray inside the sphere; false when it misses the sphere.
bool sphere_span(const Ray& ray, const Vec3& c, double R, double& t_in, double& t_out) {
  const Vec3 oc = c - ray.origin_root;
  const double along = oc.dot(ray.direction_root);
  const double perp2 = (oc - along * ray.direction_root).squaredNorm();
  if (perp2 > R * R) return false;
  const double half = std::sqrt(R * R - perp2);
  t_in = std::max(0.0, along - half);
  t_out = along + half;
  return t_out >= 0.0;
}

}  // namespace

RayHit raycast(const Ray& ray, SschView volume, double max_distance, double tolerance, int max_steps) {
  RayHit out;
  if (volume.points.empty()) return out;
  Vec3 c;
  double R, t_in, t_out;
  bounding_sphere_of(volume, c, R);
  if (!sphere_span(ray, c, R, t_in, t_out) || t_in > max_distance) return out;
  // Sphere tracing: the exact distance d from the current point is free space, so the ray can
  // advance by d without crossing the surface (Hart, "Sphere tracing", 1996). The surface lies
  // inside the bounding sphere, so tracing starts at its entry and stops at its exit.
  DistanceCache cache;
  double t = t_in;
  for (int step = 0; step < max_steps && t <= std::min(max_distance, t_out); ++step) {
    const Vec3 x = ray.origin_root + t * ray.direction_root;
    const SschView point{std::span<const Vec3>(&x, 1), 0.0};
    const double d = ssch_distance(point, volume, {}, &cache).distance;
    if (d <= tolerance) {
      out.hit = true;
      out.distance = t;
      out.point = x;
      return out;
    }
    t += d;
  }
  return out;
}

RayHit raycast(const Ray& ray, std::span<const Ssch> volumes, double max_distance, double tolerance) {
  RayHit best;
  for (std::size_t i = 0; i < volumes.size(); ++i) {
    RayHit h = raycast(ray, volumes[i].view(), std::min(max_distance, best.distance), tolerance);
    if (h.hit && h.distance < best.distance) {
      best = h;
      best.object = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace kinsweep::viz
