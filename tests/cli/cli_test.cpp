// The command-line contract: exit codes, the JSON of `sweep --json`, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace kinsweep {
namespace {

using json = nlohmann::json;
using testing::run_cli;
using testing::write_temp;

const std::string kJustin = std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf";

const char* kFig8State = R"({"joints": {
  "torso_j2": {"interval": [0.15, 0.18]}, "left_arm_j1": {"interval": [-0.7, -0.64]},
  "right_arm_j4": {"position": -0.2, "velocity": 0.3},
  "vehicle": {"pose": [0, 0, 0], "position_error": 0.02, "angle_error": 0.01,
              "s": [0.18, 0.22], "alpha": [0.05, 0.08]}}})";

TEST(Cli, SweepJsonContract) {
  const auto r = run_cli("sweep " + kJustin + " --state " + write_temp("s.json", kFig8State) + " --json");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["root"], "world");
  EXPECT_TRUE(out["safety_distance"].is_number());
  EXPECT_TRUE(out["stop"].is_boolean());
  ASSERT_TRUE(out["bodies"].is_array());
  for (const json& b : out["bodies"]) {
    EXPECT_TRUE(b["name"].is_string());
    EXPECT_TRUE(b["link"].is_string());
    ASSERT_FALSE(b["volumes"].empty());
    EXPECT_EQ(b["volumes"][0]["frame"], b["link"]);            // starts at the body's link
    EXPECT_EQ(b["volumes"].back()["frame"], "world");         // ends at the root
    for (const json& v : b["volumes"]) {
      EXPECT_GE(v["radius"].get<double>(), 0.0);
      for (const json& p : v["points"]) EXPECT_EQ(p.size(), 3u);
    }
  }
  bool any_stop = false;
  for (const json& p : out["pairs"]) {
    EXPECT_TRUE(p["a"].is_string() && p["b"].is_string() && p["frame"].is_string());
    EXPECT_GE(p["distance"].get<double>(), 0.0);
    any_stop |= p["distance"].get<double>() <= out["safety_distance"].get<double>();
  }
  EXPECT_EQ(out["stop"].get<bool>(), any_stop);
  EXPECT_EQ(r.exit_code, any_stop ? 3 : 0);
  // Adjacent links are never paired; the environment is fixed in the root frame and
  // lifted through the mobile base's joints into base_link.
  for (const json& p : out["pairs"]) {
    EXPECT_FALSE(p["a"] == "base_link" && p["b"] == "torso_1");
    if (p["a"] == "table" && p["b"] == "left_hand") {
      EXPECT_EQ(p["frame"], "base_link");
      EXPECT_EQ(p["lifted"]["body"], "table");
    }
  }
}

TEST(Cli, CheckPrintsTableAndVerdict) {
  const auto r = run_cli("check " + kJustin + " --state " + write_temp("s.json", R"({"joints": {}})"));
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  EXPECT_NE(r.out.find("verdict: "), std::string::npos);
  EXPECT_NE(r.out.find("distance [m]"), std::string::npos);
}

TEST(Cli, DemoRuns) {
  const auto r = run_cli("demo --steps 20");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("verdict"), std::string::npos);
  EXPECT_NE(r.out.find("cycle time median"), std::string::npos);
}

// --package-path NAME=DIR finds package:// meshes; a malformed one and a .xacro model are
// input errors that say what to do.
TEST(Cli, PackagePathOption) {
  const std::string state = write_temp("pkg_state.json", R"({"joints": {}})");
  const std::string dir = state.substr(0, state.rfind('/')) + "/pkg_mesh";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/t.stl") << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                   "vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
  const std::string urdf = write_temp("pkg_robot.urdf", R"(<?xml version="1.0"?>
<robot name="r"><link name="base"><collision><geometry><mesh filename="package://mine/t.stl"/></geometry></collision></link></robot>
)");
  auto r = run_cli("check " + urdf + " --state " + state);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("package://mine/t.stl"), std::string::npos) << r.err;
  r = run_cli("check " + urdf + " --state " + state + " --package-path mine=" + dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r = run_cli("check " + urdf + " --state " + state + " --package-path mine");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("NAME=DIR"), std::string::npos) << r.err;
  r = run_cli("check " + write_temp("r.urdf.xacro", "<robot/>") + " --state " + state);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("xacro"), std::string::npos) << r.err;
}

struct BadInput {
  const char* name;
  const char* state;   // STATE.json text, or null to use a bad model instead
  const char* model;   // model text (URDF or YAML), or null for justin_like
  const char* ext;
  const char* expect;  // must appear in the message
};

const BadInput kBad[] = {
    {"nan_literal", R"({"joints": {"torso_j1": {"interval": [NaN, 1]}}})", nullptr, "", "malformed JSON"},
    {"infinite", R"({"joints": {"torso_j1": {"interval": [0, 1e999]}}})", nullptr, "", "1e999"},
    {"unknown_joint", R"({"joints": {"elbow_of_nobody": {"interval": [0, 1]}}})", nullptr, "", "elbow_of_nobody"},
    {"inverted", R"({"joints": {"torso_j1": {"interval": [0.5, 0.1]}}})", nullptr, "", "inverted"},
    {"not_a_number", R"({"joints": {"torso_j1": {"position": "fast"}}})", nullptr, "", "torso_j1"},
    {"unknown_key", R"({"joints": {"vehicle": {"speed": 1}}})", nullptr, "", "speed"},
    {"malformed_state", R"({"joints": )", nullptr, "", "malformed JSON"},
    {"malformed_urdf", R"({"joints": {}})", "<robot name='x'><link name='a'></robot>", ".urdf", "x.urdf"},
    {"malformed_yaml", R"({"joints": {}})", "urdf: [unclosed\n  - : :", ".yaml", "x.yaml"},
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsTwoNamingTheInputAndStops) {
  const BadInput& c = GetParam();
  const std::string model = c.model ? write_temp(std::string("x") + c.ext, c.model) : kJustin;
  const std::string state = write_temp("bad.json", c.state);
  for (const char* cmd : {"check", "sweep"}) {
    const auto r = run_cli(std::string(cmd) + " " + model + " --state " + state + (cmd[0] == 's' ? " --json" : ""));
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find("verdict: STOP"), std::string::npos) << c.name;
    EXPECT_EQ(r.out.find("SAFE"), std::string::npos) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, CliBadInput, ::testing::ValuesIn(kBad), [](const auto& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace kinsweep
