// `kinsweep export`: the Panda's swept volumes and static bodies in every format, reloaded.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_run.hpp"
#include "kinsweep/fitting/mesh_hull.hpp"
#include "kinsweep/io/load_model.hpp"

namespace kinsweep {
namespace {

const std::string kData = KINSWEEP_TEST_DATA;

std::string export_args(const std::string& out, const std::string& extra = "") {
  return "export " + kData + "/panda/panda.urdf --srdf " + kData + "/panda/panda.srdf --state " + kData +
         "/panda_moving_state.json --out " + out + " --segments 8" + extra;
}

TEST(ExportCommand, PandaInEveryFormatReloads) {
  const Model model = load_model(kData + "/panda/panda.urdf");
  for (const std::string ext : {"obj", "ply", "gltf"}) {
    for (const bool bodies : {false, true}) {
      const std::string out = testing::write_temp(std::string(bodies ? "bodies." : "swept.") + ext, "");
      const auto run = testing::run_cli(export_args(out, bodies ? " --static" : ""));
      ASSERT_EQ(run.exit_code, 0) << run.err;
      EXPECT_NE(run.out.find(bodies ? "bodies" : "swept volumes"), std::string::npos);
      // Reloaded by assimp (the loader of the model's own meshes).
      const std::vector<Vec3> vertices = load_mesh_vertices(out);
      EXPECT_GT(vertices.size(), 100u * model.bodies().size() / 4) << out;
      for (const Vec3& v : vertices) ASSERT_LT(v.norm(), 2.0) << out;  // the Panda's reach, and some
      if (ext == "gltf") {
        std::ifstream in(out);
        const nlohmann::json doc = nlohmann::json::parse(in);
        ASSERT_EQ(doc["nodes"].size(), model.bodies().size());
        EXPECT_EQ(doc["nodes"][0]["name"], model.bodies()[0].name);
        EXPECT_EQ(doc["materials"][0].contains("alphaMode"), !bodies);  // swept volumes are translucent
      }
    }
  }
}

TEST(ExportCommand, UnknownFormatIsAnInputError) {
  const std::string out = testing::write_temp("swept.stl", "");
  const auto run = testing::run_cli(export_args(out));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("swept.stl"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace kinsweep
