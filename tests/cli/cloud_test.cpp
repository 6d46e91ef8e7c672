// `kinsweep check` and `kinsweep sweep` with a sensed cloud: the shared Kinect sequence
// seen by a head camera on the bundled Justin-class model, frame by frame; the JSON
// environment section; far and near clouds; and input errors (exit 2, STOP).
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.hpp"

namespace kinsweep {
namespace {

using json = nlohmann::json;
using testing::run_cli;
using testing::write_temp;

const std::string kModel = std::string(KINSWEEP_SOURCE_DIR) + "/models/justin_like/justin_like.yaml";
const std::string kFig8 = std::string(KINSWEEP_TEST_DATA) + "/justin_like_fig8_state.json";
const std::string kSeq = std::string(KINSWEEP_TEST_DATA) + "/sensors/pcl_kinect_sequence/";
const char* kFrames[] = {"frame_20121214T142255.814212", "frame_20121214T142256.068683", "frame_20121214T142256.332395"};

// A Kinect on the head, looking along the head's +x (optical z), image x to the head's -y.
// T_camera_frame maps head coordinates to camera coordinates.
std::string head_camera() {
  return write_temp("head_camera.json", R"({
    "intrinsics": {"fx": 525, "fy": 525, "cx": 320, "cy": 240, "width": 640, "height": 480},
    "frame": "head",
    "T_camera_frame": [[0, -1, 0, 0], [0, 0, -1, 0.05], [1, 0, 0, -0.1], [0, 0, 0, 1]]})");
}

// Arms raised forward, clear of the base: SAFE without a cloud.
std::string arms_forward() {
  return write_temp("arms_forward.json",
                    R"({"joints": {"left_arm_j1": {"interval": [1.2, 1.2]}, "right_arm_j1": {"interval": [1.2, 1.2]}}})");
}

TEST(CloudCli, KinectSequenceFrameByFrameThroughCheck) {
  const std::string cam = head_camera();
  for (const char* frame : kFrames) {
    SCOPED_TRACE(frame);
    const std::string cloud = kSeq + frame + ".pcd";
    const auto check = run_cli("check " + kModel + " --state " + kFig8 + " --cloud " + cloud + " --camera " + cam);
    ASSERT_TRUE(check.exit_code == 0 || check.exit_code == 3) << check.err;
    EXPECT_NE(check.out.find("checked in 'vehicle/orientation'"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find("(cloud)"), std::string::npos);
    EXPECT_NE(check.out.find("30 cloud pairs"), std::string::npos) << check.out;
    EXPECT_NE(check.out.find(check.exit_code == 3 ? "verdict: STOP" : "verdict: SAFE"), std::string::npos);

    const auto sweep = run_cli("sweep " + kModel + " --state " + kFig8 + " --cloud " + cloud + " --camera " + cam + " --json");
    ASSERT_EQ(sweep.exit_code, check.exit_code) << sweep.err;
    const json doc = json::parse(sweep.out);
    const json& env = doc.at("environment");
    EXPECT_EQ(env.at("frame"), "head");
    EXPECT_EQ(env.at("check_frame"), "vehicle/orientation");
    EXPECT_EQ(env.at("points_in"), 640 * 480);
    const std::size_t used = env.at("points_used"), non_finite = env.at("non_finite"), self = env.at("self_filtered");
    EXPECT_EQ(used + non_finite + self + env.at("outside_region").get<std::size_t>() + env.at("ground").get<std::size_t>(),
              640u * 480u);
    EXPECT_GT(non_finite, 30000u);  // the Kinect's pixels without a reading
    EXPECT_EQ(env.at("point_radius"), 0.01);
    EXPECT_EQ(env.at("resolution"), 0.02);
    EXPECT_EQ(env.at("pairs").size(), 30u);
    for (const json& p : env.at("pairs")) {
      EXPECT_EQ(p.at("frame"), "vehicle/orientation");
      EXPECT_FALSE(p.at("lower_bound_only").get<bool>());  // exact without a budget
      EXPECT_EQ(p.at("witness_body").size(), 3u);
    }
    EXPECT_EQ(doc.at("stop").get<bool>(), sweep.exit_code == 3);
    // Deterministic: the same input gives the same document.
    const auto again = run_cli("sweep " + kModel + " --state " + kFig8 + " --cloud " + cloud + " --camera " + cam + " --json");
    EXPECT_EQ(json::parse(again.out).at("environment"), env);
  }
}

// The viewing commands place a sensor attached to a link at the capture configuration:
// --capture-state equal to the shown state changes nothing, another one moves the cells.
TEST(CloudCli, ViewersPlaceAnAttachedSensorAtTheCaptureState) {
  const std::string cloud = kSeq + kFrames[0] + ".pcd", cam = head_camera();
  const auto cells = [&](const std::string& name, const std::string& capture) {
    const std::string ply = write_temp(name + ".ply", ""), mesh = write_temp(name + "_mesh.ply", "");
    const auto r = run_cli("export " + kModel + " --state " + kFig8 + " --out " + mesh + " --cloud " + cloud +
                           " --sensor " + cam + " --cells-ply " + ply + capture);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(ply, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string shown = cells("shown", "");
  ASSERT_GT(shown.size(), 1000u);
  EXPECT_EQ(cells("same", " --capture-state " + kFig8), shown);
  const std::string turned = write_temp("head_turned.json", R"({"joints": {"neck_j1": {"interval": [0.6, 0.6]}}})");
  EXPECT_NE(cells("turned", " --capture-state " + turned), shown);
}

TEST(CloudCli, DepthImageWithTheCameraIntrinsics) {
  const std::string cam = head_camera();
  const auto r = run_cli("sweep " + kModel + " --state " + kFig8 + " --depth " + kSeq + kFrames[0] +
                         "_depth.tiff --camera " + cam + " --json");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  const json env = json::parse(r.out).at("environment");
  EXPECT_EQ(env.at("points_in"), 640 * 480);
  EXPECT_GT(env.at("points_used").get<int>(), 200000);
}

TEST(CloudCli, FarCloudIsSafeNearCloudStops) {
  const std::string state = arms_forward();
  ASSERT_EQ(run_cli("check " + kModel + " --state " + state).exit_code, 0);
  // A room camera at the root's origin, and clouds in its frame (the root's axes).
  const std::string cam = write_temp("room_camera.json", R"({
    "intrinsics": {"fx": 525, "fy": 525, "cx": 320, "cy": 240, "width": 640, "height": 480},
    "T_camera_root": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})");
  const std::string far = write_temp("far.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                                "property float z\nend_header\n0 0 3.5\n0.5 0.5 3.2\n");
  auto r = run_cli("check " + kModel + " --state " + state + " --cloud " + far + " --camera " + cam);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("checked in 'world'"), std::string::npos) << r.out;
  // Above the head (about 1.9 m up at the null state), within reach of the moving obstacle.
  const std::string near = write_temp("near.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                                  "property float z\nend_header\n0 0 2.6\n");
  r = run_cli("check " + kModel + " --state " + state + " --cloud " + near + " --camera " + cam);
  const int still = r.exit_code;
  r = run_cli("check " + kModel + " --state " + state + " --cloud " + near + " --camera " + cam +
              " --obstacle-speed 2.0 --cloud-age 0.5");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_LE(still, 3);
  // A cloud without a camera is in the root frame.
  r = run_cli("check " + kModel + " --state " + state + " --cloud " + far);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CloudCli, InputErrorsNameTheFileAndStop) {
  const std::string cam = head_camera();
  const std::string cloud = kSeq + std::string(kFrames[0]) + ".pcd";
  struct Case {
    std::string args, expect;
  };
  const std::string bad_frame = write_temp("bad_frame.json", R"({
    "intrinsics": {"fx": 525, "fy": 525, "cx": 320, "cy": 240, "width": 640, "height": 480},
    "frame": "no_such_link", "T_camera_frame": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]})");
  const std::string bad_pose = write_temp("bad_pose.json", R"({
    "intrinsics": {"fx": 525, "fy": 525, "cx": 320, "cy": 240, "width": 640, "height": 480},
    "frame": "head", "T_camera_frame": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, NaN], [0, 0, 0, 1]]})");
  const std::string garbage = write_temp("garbage.pcd", "this is not a pcd file\n");
  const Case cases[] = {
      {"--cloud /nonexistent/cloud.pcd --camera " + cam, "/nonexistent/cloud.pcd"},
      {"--cloud " + garbage + " --camera " + cam, "garbage.pcd"},
      {"--cloud " + cloud + " --camera " + bad_frame, "no_such_link"},
      {"--cloud " + cloud + " --camera " + bad_pose, "bad_pose.json"},
      {"--cloud " + cloud + " --camera /nonexistent/cam.json", "/nonexistent/cam.json"},
      {"--depth " + kSeq + kFrames[0] + "_depth.tiff", "--camera"},
      {"--cloud /tmp/x.xyz --camera " + cam, "x.xyz"},
      // Intervals have no stop time: a moving obstacle needs a horizon.
      {"--cloud " + cloud + " --camera " + cam + " --obstacle-speed 1.6", "horizon"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = run_cli("check " + kModel + " --state " + kFig8 + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("STOP"), std::string::npos) << r.err;
  }
  // With the horizon the same cloud is checked.
  const auto r = run_cli("check " + kModel + " --state " + kFig8 + " --cloud " + cloud + " --camera " + cam +
                         " --obstacle-speed 1.6 --horizon 0.3");
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3) << r.err;
  EXPECT_NE(r.out.find("stop time 0.300"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace kinsweep
