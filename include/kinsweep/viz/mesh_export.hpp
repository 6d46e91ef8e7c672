// Writing named, coloured triangle meshes as OBJ, PLY and glTF 2.0.
#pragma once

#include <ostream>
#include <span>
#include <string>

#include "kinsweep/viz/triangle_mesh.hpp"

namespace kinsweep::viz {

/// Wavefront OBJ: one `o` group per mesh, vertex normals, per-vertex colour as the common
/// `v x y z r g b` extension.
void write_obj(std::span<const NamedMesh> meshes, std::ostream& out);

/// ASCII PLY: all meshes in one file, per-vertex normals and uchar RGBA colours.
void write_ply(std::span<const NamedMesh> meshes, std::ostream& out);

/// glTF 2.0 JSON with the binary buffer embedded as a base64 data URI: one mesh, node and
/// material per NamedMesh (baseColorFactor = rgba, alphaMode BLEND when alpha < 1).
std::string to_gltf(std::span<const NamedMesh> meshes);

/// Writes `path` in the format its extension names (.obj, .ply, .gltf); Error otherwise.
void write_mesh_file(const std::string& path, std::span<const NamedMesh> meshes);

}  // namespace kinsweep::viz
