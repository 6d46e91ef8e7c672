// Mesh export: the glTF JSON parsed back field by field (counts, min/max, byte lengths, the
// decoded buffer), and every format reloaded by assimp as the independent validator.
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kinsweep/core/error.hpp"
#include "kinsweep/viz/mesh_export.hpp"
#include "kinsweep/viz/ssch_mesh.hpp"

namespace kinsweep::viz {
namespace {

using json = nlohmann::json;

std::vector<NamedMesh> sample_meshes() {
  const std::vector<Vec3> capsule{{0, 0, 0}, {0.5, 0.2, -0.1}};
  const std::vector<Vec3> box{{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {1, 1, -1},
                              {-1, -1, 2},  {1, -1, 2},  {-1, 1, 2},  {1, 1, 2}};
  std::vector<NamedMesh> meshes(3);
  meshes[0] = {"upper arm", tessellate(SschView{capsule, 0.1}, {12}), {1.0f, 0.5f, 0.0f, 0.4f}};
  meshes[1] = {"box", tessellate(SschView{box, 0.0}), {0.0f, 0.25f, 1.0f, 1.0f}};
  meshes[2] = {"nothing", {}, {1, 1, 1, 1}};  // a segment with r = 0 has no surface
  return meshes;
}

std::vector<std::uint8_t> decode_base64(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto v = alphabet.find(c);
    EXPECT_NE(v, std::string::npos);
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xff));
    }
  }
  return out;
}

template <class T>
T read(const std::vector<std::uint8_t>& buffer, std::size_t offset) {
  T value;
  std::memcpy(&value, buffer.data() + offset, sizeof(T));
  return value;
}

TEST(Gltf, FieldsMatchTheMeshes) {
  const std::vector<NamedMesh> meshes = sample_meshes();
  const json doc = json::parse(to_gltf(meshes));
  EXPECT_EQ(doc["asset"]["version"], "2.0");
  ASSERT_EQ(doc["nodes"].size(), 3u);
  ASSERT_EQ(doc["scenes"][0]["nodes"].size(), 3u);
  ASSERT_EQ(doc["meshes"].size(), 2u);
  ASSERT_EQ(doc["materials"].size(), 2u);
  EXPECT_FALSE(doc["nodes"][2].contains("mesh"));
  EXPECT_EQ(doc["nodes"][2]["name"], "nothing");

  const std::string prefix = "data:application/octet-stream;base64,";
  const std::string uri = doc["buffers"][0]["uri"];
  ASSERT_EQ(uri.rfind(prefix, 0), 0u);
  const std::vector<std::uint8_t> buffer = decode_base64(uri.substr(prefix.size()));
  ASSERT_EQ(buffer.size(), doc["buffers"][0]["byteLength"].get<std::size_t>());

  std::size_t total = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    const TriangleMesh& mesh = meshes[k].mesh;
    const json& node = doc["nodes"][k];
    EXPECT_EQ(node["name"], meshes[k].name);
    const json& gm = doc["meshes"][node["mesh"].get<std::size_t>()];
    EXPECT_EQ(gm["name"], meshes[k].name);
    const json& prim = gm["primitives"][0];
    const json& material = doc["materials"][prim["material"].get<std::size_t>()];
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(material["pbrMetallicRoughness"]["baseColorFactor"][c].get<float>(), meshes[k].rgba[c]);
    EXPECT_EQ(material.contains("alphaMode"), meshes[k].rgba[3] < 1.0f);
    if (meshes[k].rgba[3] < 1.0f) EXPECT_EQ(material["alphaMode"], "BLEND");

    const json& position = doc["accessors"][prim["attributes"]["POSITION"].get<std::size_t>()];
    const json& normal = doc["accessors"][prim["attributes"]["NORMAL"].get<std::size_t>()];
    const json& indices = doc["accessors"][prim["indices"].get<std::size_t>()];
    EXPECT_EQ(position["count"], mesh.vertices.size());
    EXPECT_EQ(normal["count"], mesh.vertices.size());
    EXPECT_EQ(indices["count"], 3 * mesh.triangles.size());
    EXPECT_EQ(indices["componentType"], 5125);
    EXPECT_EQ(position["componentType"], 5126);
    for (int c = 0; c < 3; ++c) {
      float lo = std::numeric_limits<float>::infinity(), hi = -lo;
      for (const Vec3& v : mesh.vertices) {
        lo = std::min(lo, static_cast<float>(v[c]));
        hi = std::max(hi, static_cast<float>(v[c]));
      }
      EXPECT_EQ(position["min"][c].get<float>(), lo);
      EXPECT_EQ(position["max"][c].get<float>(), hi);
    }
    const json& pv = doc["bufferViews"][position["bufferView"].get<std::size_t>()];
    const json& nv = doc["bufferViews"][normal["bufferView"].get<std::size_t>()];
    const json& iv = doc["bufferViews"][indices["bufferView"].get<std::size_t>()];
    EXPECT_EQ(pv["byteLength"], 12 * mesh.vertices.size());
    EXPECT_EQ(nv["byteLength"], 12 * mesh.vertices.size());
    EXPECT_EQ(iv["byteLength"], 12 * mesh.triangles.size());
    EXPECT_EQ(iv["target"], 34963);
    total += pv["byteLength"].get<std::size_t>() + nv["byteLength"].get<std::size_t>() +
             iv["byteLength"].get<std::size_t>();
    // The buffer holds exactly the mesh.
    const std::size_t po = pv["byteOffset"], io = iv["byteOffset"];
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(read<float>(buffer, po + 12 * i + 4 * c), static_cast<float>(mesh.vertices[i][c]));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(read<std::uint32_t>(buffer, io + 12 * t + 4 * c), mesh.triangles[t][c]);
  }
  EXPECT_EQ(total, buffer.size());
}

TEST(Gltf, NoMeshesIsStillValid) {
  const json doc = json::parse(to_gltf({}));
  EXPECT_EQ(doc["asset"]["version"], "2.0");
  EXPECT_FALSE(doc.contains("buffers"));
}

/// The scene assimp reads from `text` (format by extension hint), no post-processing.
const aiScene* import(Assimp::Importer& importer, const std::string& text, const char* hint) {
  const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), 0, hint);
  EXPECT_NE(scene, nullptr) << importer.GetErrorString();
  return scene;
}

TEST(Export, AssimpReadsTheGltf) {
  const std::vector<NamedMesh> meshes = sample_meshes();
  Assimp::Importer importer;
  const aiScene* scene = import(importer, to_gltf(meshes), "gltf");
  ASSERT_NE(scene, nullptr);
  ASSERT_EQ(scene->mNumMeshes, 2u);
  for (unsigned k = 0; k < 2; ++k) {
    const aiMesh* m = scene->mMeshes[k];
    EXPECT_EQ(m->mNumVertices, meshes[k].mesh.vertices.size());
    EXPECT_EQ(m->mNumFaces, meshes[k].mesh.triangles.size());
    EXPECT_TRUE(m->HasNormals());
    aiColor4D colour;
    ASSERT_EQ(scene->mMaterials[m->mMaterialIndex]->Get(AI_MATKEY_BASE_COLOR, colour), aiReturn_SUCCESS);
    EXPECT_FLOAT_EQ(colour.r, meshes[k].rgba[0]);
    EXPECT_FLOAT_EQ(colour.a, meshes[k].rgba[3]);
  }
}

TEST(Export, AssimpReadsTheObjWithColours) {
  const std::vector<NamedMesh> meshes = sample_meshes();
  std::ostringstream out;
  write_obj(meshes, out);
  Assimp::Importer importer;
  const aiScene* scene = import(importer, out.str(), "obj");
  ASSERT_NE(scene, nullptr);
  std::size_t faces = 0;
  bool coloured = false;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[k];
    faces += m->mNumFaces;
    if (m->mNumFaces == meshes[0].mesh.triangles.size() && m->HasVertexColors(0)) {
      EXPECT_NEAR(m->mColors[0][0].r, 1.0, 1e-4);
      EXPECT_NEAR(m->mColors[0][0].g, 0.5, 1e-4);
      coloured = true;
    }
    for (unsigned i = 0; i < m->mNumVertices; ++i) ASSERT_LE(std::abs(m->mVertices[i].z), 2.2f);
  }
  EXPECT_EQ(faces, meshes[0].mesh.triangles.size() + meshes[1].mesh.triangles.size());
  EXPECT_TRUE(coloured);
  EXPECT_NE(out.str().find("o upper_arm\n"), std::string::npos);
}

TEST(Export, AssimpReadsThePlyWithColours) {
  const std::vector<NamedMesh> meshes = sample_meshes();
  std::ostringstream out;
  write_ply(meshes, out);
  Assimp::Importer importer;
  const aiScene* scene = import(importer, out.str(), "ply");
  ASSERT_NE(scene, nullptr);
  ASSERT_EQ(scene->mNumMeshes, 1u);
  const aiMesh* m = scene->mMeshes[0];
  EXPECT_EQ(m->mNumFaces, meshes[0].mesh.triangles.size() + meshes[1].mesh.triangles.size());
  EXPECT_EQ(m->mNumVertices, meshes[0].mesh.vertices.size() + meshes[1].mesh.vertices.size());
  ASSERT_TRUE(m->HasVertexColors(0));
  EXPECT_NEAR(m->mColors[0][0].g, 128.0 / 255.0, 1e-3);
  EXPECT_NEAR(m->mColors[0][0].a, 102.0 / 255.0, 1e-3);
  const std::size_t last = meshes[0].mesh.vertices.size();
  EXPECT_NEAR(m->mColors[0][last].b, 1.0, 1e-3);
  EXPECT_NEAR(m->mVertices[last].x, meshes[1].mesh.vertices[0].x(), 1e-6);
}

TEST(Export, WritesTheFormatTheExtensionNames) {
  const std::vector<NamedMesh> meshes = sample_meshes();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("kinsweep_mesh_export_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const char* name : {"scene.obj", "scene.PLY", "scene.gltf"}) {
    const std::string path = (dir / name).string();
    write_mesh_file(path, meshes);
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path, 0);
    ASSERT_NE(scene, nullptr) << name << ": " << importer.GetErrorString();
    EXPECT_GE(scene->mNumMeshes, 1u) << name;
  }
  try {
    write_mesh_file((dir / "scene.stl").string(), meshes);
    FAIL() << "no error for .stl";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scene.stl"), std::string::npos);
  }
  EXPECT_THROW(write_mesh_file((dir / "missing" / "scene.obj").string(), meshes), Error);
  std::filesystem::remove_all(dir);
}

TEST(Export, RejectsInconsistentMeshes) {
  std::vector<NamedMesh> meshes = sample_meshes();
  meshes[0].mesh.normals.pop_back();
  std::ostringstream out;
  EXPECT_THROW(write_obj(meshes, out), Error);
  meshes = sample_meshes();
  meshes[1].mesh.triangles[0][1] = 1000000;
  EXPECT_THROW(to_gltf(meshes), Error);
}

}  // namespace
}  // namespace kinsweep::viz
