// OBJ, PLY and glTF 2.0 writers for named, coloured meshes. Formats: docs/visualisation.md.
#include "kinsweep/viz/mesh_export.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>

#include "kinsweep/core/error.hpp"

namespace kinsweep::viz {
namespace {

using json = nlohmann::json;

/// OBJ group names end at whitespace.
std::string obj_name(const std::string& name) {
  std::string s = name.empty() ? "mesh" : name;
  for (char& c : s)
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  return s;
}

int colour_byte(float c) { return static_cast<int>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); }

void check_mesh(const NamedMesh& m) {
  const TriangleMesh& mesh = m.mesh;
  require(mesh.normals.empty() || mesh.normals.size() == mesh.vertices.size(),
          "mesh export: mesh '" + m.name + "' has " + std::to_string(mesh.normals.size()) + " normals for " +
              std::to_string(mesh.vertices.size()) + " vertices");
  for (const auto& t : mesh.triangles)
    for (std::uint32_t i : t)
      require(i < mesh.vertices.size(), "mesh export: mesh '" + m.name + "' has a triangle index out of range");
}

Vec3 normal_of(const TriangleMesh& mesh, std::size_t i) {
  return mesh.normals.empty() ? Vec3(Vec3::UnitZ()) : mesh.normals[i];
}

void print(std::ostream& out, const char* format, double a, double b, double c) {
  char line[96];
  std::snprintf(line, sizeof(line), format, a, b, c);
  out << line;
}

std::string base64(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  s.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t a = bytes[i];
    const std::uint32_t b = i + 1 < bytes.size() ? bytes[i + 1] : 0u;
    const std::uint32_t c = i + 2 < bytes.size() ? bytes[i + 2] : 0u;
    const std::uint32_t triple = (a << 16) | (b << 8) | c;
    s += kAlphabet[(triple >> 18) & 63];
    s += kAlphabet[(triple >> 12) & 63];
    s += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    s += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return s;
}

template <class T>
void append(std::vector<std::uint8_t>& buffer, T value) {
  std::uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // glTF is little-endian, as every supported target
  buffer.insert(buffer.end(), bytes, bytes + sizeof(T));
}

}  // namespace

void write_obj(std::span<const NamedMesh> meshes, std::ostream& out) {
  out << "# kinsweep mesh export: " << meshes.size() << " meshes, vertex colours as v x y z r g b\n";
  std::size_t base = 1;  // OBJ indices are 1-based and global
  for (const NamedMesh& m : meshes) {
    check_mesh(m);
    const TriangleMesh& mesh = m.mesh;
    out << "o " << obj_name(m.name) << "\n";
    char line[160];
    for (const Vec3& v : mesh.vertices) {
      std::snprintf(line, sizeof(line), "v %.9g %.9g %.9g %.4f %.4f %.4f\n", v.x(), v.y(), v.z(), m.rgba[0], m.rgba[1],
                    m.rgba[2]);
      out << line;
    }
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Vec3 n = normal_of(mesh, i);
      print(out, "vn %.6f %.6f %.6f\n", n.x(), n.y(), n.z());
    }
    for (const auto& t : mesh.triangles) {
      const std::size_t a = base + t[0], b = base + t[1], c = base + t[2];
      out << "f " << a << "//" << a << ' ' << b << "//" << b << ' ' << c << "//" << c << "\n";
    }
    base += mesh.vertices.size();
  }
}

void write_ply(std::span<const NamedMesh> meshes, std::ostream& out) {
  std::size_t vertices = 0, faces = 0;
  for (const NamedMesh& m : meshes) {
    check_mesh(m);
    vertices += m.mesh.vertices.size();
    faces += m.mesh.triangles.size();
  }
  out << "ply\nformat ascii 1.0\ncomment kinsweep mesh export\n";
  std::size_t first = 0;
  for (const NamedMesh& m : meshes) {  // which vertices belong to which mesh: names survive
    out << "comment mesh " << obj_name(m.name) << " vertices " << first << " " << m.mesh.vertices.size() << "\n";
    first += m.mesh.vertices.size();
  }
  out << "element vertex " << vertices << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n"
      << "element face " << faces << "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const NamedMesh& m : meshes) {
    char colour[32];
    std::snprintf(colour, sizeof(colour), " %d %d %d %d", colour_byte(m.rgba[0]), colour_byte(m.rgba[1]),
                  colour_byte(m.rgba[2]), colour_byte(m.rgba[3]));
    for (std::size_t i = 0; i < m.mesh.vertices.size(); ++i) {
      const Vec3& v = m.mesh.vertices[i];
      const Vec3 n = normal_of(m.mesh, i);
      print(out, "%.9g %.9g %.9g", v.x(), v.y(), v.z());
      print(out, " %.6f %.6f %.6f", n.x(), n.y(), n.z());
      out << colour << "\n";
    }
  }
  std::size_t base = 0;
  for (const NamedMesh& m : meshes) {
    for (const auto& t : m.mesh.triangles) out << "3 " << base + t[0] << ' ' << base + t[1] << ' ' << base + t[2] << "\n";
    base += m.mesh.vertices.size();
  }
}

std::string to_gltf(std::span<const NamedMesh> meshes) {
  constexpr int kFloat = 5126, kUnsignedInt = 5125;
  constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
  std::vector<std::uint8_t> buffer;
  json views = json::array(), accessors = json::array(), gltf_meshes = json::array();
  json materials = json::array(), nodes = json::array(), scene_nodes = json::array();

  const auto add_view = [&](std::size_t offset, int target) {
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", buffer.size() - offset}, {"target", target}});
    return views.size() - 1;
  };
  for (const NamedMesh& m : meshes) {
    check_mesh(m);
    const TriangleMesh& mesh = m.mesh;
    json node = {{"name", m.name}};
    // glTF accessors need count >= 1: an empty mesh is a node without geometry.
    if (!mesh.vertices.empty() && !mesh.triangles.empty()) {
      require(mesh.vertices.size() <= std::numeric_limits<std::uint32_t>::max(),
              "to_gltf: mesh '" + m.name + "' has too many vertices");
      // Positions: min/max are of the stored float values, as the spec requires.
      std::size_t offset = buffer.size();
      std::array<float, 3> lo{}, hi{};
      lo.fill(std::numeric_limits<float>::infinity());
      hi.fill(-std::numeric_limits<float>::infinity());
      for (const Vec3& v : mesh.vertices)
        for (int k = 0; k < 3; ++k) {
          const auto f = static_cast<float>(v[k]);
          lo[k] = std::min(lo[k], f);
          hi[k] = std::max(hi[k], f);
          append(buffer, f);
        }
      const std::size_t position_view = add_view(offset, kArrayBuffer);
      accessors.push_back({{"bufferView", position_view}, {"componentType", kFloat}, {"count", mesh.vertices.size()},
                           {"type", "VEC3"}, {"min", lo}, {"max", hi}});
      const std::size_t position_accessor = accessors.size() - 1;

      offset = buffer.size();
      for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Vec3 n = normal_of(mesh, i);
        for (int k = 0; k < 3; ++k) append(buffer, static_cast<float>(n[k]));
      }
      const std::size_t normal_view = add_view(offset, kArrayBuffer);
      accessors.push_back({{"bufferView", normal_view}, {"componentType", kFloat}, {"count", mesh.vertices.size()},
                           {"type", "VEC3"}});
      const std::size_t normal_accessor = accessors.size() - 1;

      offset = buffer.size();
      for (const auto& t : mesh.triangles)
        for (std::uint32_t i : t) append(buffer, i);
      const std::size_t index_view = add_view(offset, kElementArrayBuffer);
      accessors.push_back({{"bufferView", index_view}, {"componentType", kUnsignedInt},
                           {"count", 3 * mesh.triangles.size()}, {"type", "SCALAR"}});
      const std::size_t index_accessor = accessors.size() - 1;

      json material = {{"name", m.name},
                       {"pbrMetallicRoughness",
                        {{"baseColorFactor", {m.rgba[0], m.rgba[1], m.rgba[2], m.rgba[3]}},
                         {"metallicFactor", 0.0},
                         {"roughnessFactor", 0.8}}}};
      if (m.rgba[3] < 1.0f) material["alphaMode"] = "BLEND";
      materials.push_back(material);

      gltf_meshes.push_back(
          {{"name", m.name},
           {"primitives",
            {{{"attributes", {{"POSITION", position_accessor}, {"NORMAL", normal_accessor}}},
              {"indices", index_accessor},
              {"material", materials.size() - 1},
              {"mode", 4}}}}});
      node["mesh"] = gltf_meshes.size() - 1;
    }
    nodes.push_back(node);
    scene_nodes.push_back(nodes.size() - 1);
  }

  json doc = {{"asset", {{"version", "2.0"}, {"generator", "kinsweep"}}},
              {"scene", 0},
              {"scenes", {{{"name", "kinsweep"}, {"nodes", scene_nodes}}}},
              {"nodes", nodes}};
  if (!gltf_meshes.empty()) {
    doc["meshes"] = gltf_meshes;
    doc["materials"] = materials;
    doc["accessors"] = accessors;
    doc["bufferViews"] = views;
    doc["buffers"] = {{{"byteLength", buffer.size()},
                       {"uri", "data:application/octet-stream;base64," + base64(buffer)}}};
  }
  return doc.dump();
}

void write_mesh_file(const std::string& path, std::span<const NamedMesh> meshes) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  require(ext == ".obj" || ext == ".ply" || ext == ".gltf",
          "mesh export: '" + path + "': unknown format, use .obj, .ply or .gltf");
  std::ofstream out(path, std::ios::binary);
  require(static_cast<bool>(out), "mesh export: cannot write '" + path + "'");
  if (ext == ".obj") write_obj(meshes, out);
  else if (ext == ".ply") write_ply(meshes, out);
  else out << to_gltf(meshes) << "\n";
  out.flush();
  require(static_cast<bool>(out), "mesh export: writing '" + path + "' failed");
}

}  // namespace kinsweep::viz
