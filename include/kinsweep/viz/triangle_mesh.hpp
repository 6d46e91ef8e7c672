// Indexed triangle mesh: what the viewers, exporters and renderers draw.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "kinsweep/core/types.hpp"

namespace kinsweep::viz {

/// Triangles index `vertices`, counter-clockwise seen from outside; `normals` is per vertex
/// (same size as vertices) and points outwards.
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Vec3> normals;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// A mesh with a name and colour, as exported and drawn (linear RGB, alpha = opacity).
struct NamedMesh {
  std::string name;
  TriangleMesh mesh;
  std::array<float, 4> rgba{0.8f, 0.8f, 0.8f, 1.0f};
};

/// The mesh mapped by X_A_B (vertices in B to vertices in A; normals rotated).
TriangleMesh transformed(const Isometry& X_A_B, const TriangleMesh& mesh_B);

}  // namespace kinsweep::viz
