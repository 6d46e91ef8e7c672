#include "kinsweep/viz/triangle_mesh.hpp"

namespace kinsweep::viz {

TriangleMesh transformed(const Isometry& X_A_B, const TriangleMesh& mesh_B) {
  TriangleMesh mesh_A;
  mesh_A.triangles = mesh_B.triangles;
  mesh_A.vertices.reserve(mesh_B.vertices.size());
  mesh_A.normals.reserve(mesh_B.normals.size());
  for (const Vec3& v : mesh_B.vertices) mesh_A.vertices.push_back(X_A_B * v);
  for (const Vec3& n : mesh_B.normals) mesh_A.normals.push_back(X_A_B.linear() * n);
  return mesh_A;
}

}  // namespace kinsweep::viz
