// `kinsweep calibrate` on the 29-label fixture of tests/data/ar (written by kinsweep_fig6
// --write-fixture): the pose matches the recorded true camera, link-frame labels resolve with
// --model/--state, and bad input exits 2 naming the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace kinsweep {
namespace {

using json = nlohmann::json;

const std::string kData = KINSWEEP_TEST_DATA;

Eigen::Matrix4d matrix(const json& rows) {
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = rows.at(r).at(c).get<double>();
  return m;
}

Eigen::Matrix4d true_camera() {
  std::ifstream in(kData + "/ar/justin_like_29_camera.json");
  return matrix(json::parse(in).at("T_camera_root"));
}

// Camera centre distance [m] and relative rotation angle [deg] of two T_camera_root.
std::pair<double, double> errors(const Eigen::Matrix4d& a, const Eigen::Matrix4d& b) {
  const Eigen::Matrix3d Ra = a.topLeftCorner<3, 3>(), Rb = b.topLeftCorner<3, 3>();
  const Eigen::Vector3d ca = -Ra.transpose() * a.topRightCorner<3, 1>(), cb = -Rb.transpose() * b.topRightCorner<3, 1>();
  return {(ca - cb).norm(), Eigen::AngleAxisd(Ra * Rb.transpose()).angle() * 180 / M_PI};
}

TEST(Calibrate, TwentyNineLabelsGiveTheTrueCamera) {
  const auto r = testing::run_cli("calibrate " + kData + "/ar/justin_like_29_labels.json --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json out = json::parse(r.out);
  const auto [pos, rot] = errors(matrix(out.at("T_camera_root")), true_camera());
  EXPECT_LT(pos, 0.01);
  EXPECT_LT(rot, 0.2);
  EXPECT_EQ(out.at("labels").get<int>(), 29);
  EXPECT_NEAR(out.at("rms_px").get<double>(), 0.5 * std::sqrt(2.0), 0.25);  // 0.5 px per axis
  EXPECT_EQ(out.at("residuals_px").size(), 29u);
  EXPECT_EQ(out.at("covariance").size(), 6u);
  EXPECT_EQ(out.at("std_position_m").size(), 3u);
  EXPECT_LT(out.at("std_position_m").at(0).get<double>(), 0.01);
  EXPECT_TRUE(out.at("warnings").empty());
  for (const char* key : {"fx", "fy", "cx", "cy", "width", "height"}) EXPECT_TRUE(out.at("intrinsics").contains(key)) << key;
  std::printf("calibrate on the fixture: position error %.2f mm, rotation error %.4f deg\n", 1000 * pos, rot);
}

TEST(Calibrate, LinkFrameLabelsWithModelAndState) {
  const std::string model = kData + "/justin_like/justin_like.urdf";
  // The file names its state; --state gives the same one explicitly.
  for (const std::string& extra : {std::string(), " --state " + kData + "/ar/justin_like_29_state.json"}) {
    const auto r = testing::run_cli("calibrate " + kData + "/ar/justin_like_29_link_labels.json --json --model " + model + extra);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto [pos, rot] = errors(matrix(json::parse(r.out).at("T_camera_root")), true_camera());
    EXPECT_LT(pos, 0.01);
    EXPECT_LT(rot, 0.2);
  }
  // At the null configuration (wrong for these labels) the fit is poor and says so.
  const std::string null_state = testing::write_temp("null_state.json", R"({"joints": {}})");
  const auto wrong = testing::run_cli("calibrate " + kData + "/ar/justin_like_29_link_labels.json --json --model " + model +
                                      " --state " + null_state);
  ASSERT_EQ(wrong.exit_code, 0) << wrong.err;
  EXPECT_GT(json::parse(wrong.out).at("rms_px").get<double>(), 5.0);
  EXPECT_NE(wrong.out.find("large residuals"), std::string::npos);

  const auto no_model = testing::run_cli("calibrate " + kData + "/ar/justin_like_29_link_labels.json --json");
  EXPECT_EQ(no_model.exit_code, 2);
  EXPECT_NE(no_model.err.find("--model"), std::string::npos) << no_model.err;
}

TEST(Calibrate, OutputIsACameraFileAndTextIsReadable) {
  const std::string out = testing::write_temp("calibrated_camera.json", "");
  const auto r = testing::run_cli("calibrate " + kData + "/ar/justin_like_29_labels.json --ransac --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("rms"), std::string::npos);
  EXPECT_NE(r.out.find("left_hand"), std::string::npos);  // residual table names the labels
  std::ifstream in(out);
  const json cam = json::parse(in);
  EXPECT_TRUE(cam.contains("intrinsics"));
  const auto [pos, rot] = errors(matrix(cam.at("T_camera_root")), true_camera());
  EXPECT_LT(pos, 0.01);
  EXPECT_LT(rot, 0.2);
  // Fed back as the labels' camera: `kinsweep render` accepts it (a valid camera file).
  const std::string png = testing::write_temp("calibrated.png", "");
  const auto render = testing::run_cli("render " + kData + "/justin_like/justin_like.urdf --state " + kData +
                                       "/ar/justin_like_29_state.json --camera " + out + " --out " + png);
  EXPECT_EQ(render.exit_code, 0) << render.err;
}

TEST(Calibrate, BadInputExitsTwo) {
  const std::string two = testing::write_temp(
      "two_labels.json", R"({"intrinsics": {"fx": 900, "fy": 900, "cx": 512, "cy": 384, "width": 1024, "height": 768},
        "labels": [{"pixel": [1, 2], "point": [0, 0, 1]}, {"pixel": [3, 4], "point": [0, 1, 1]}]})");
  const auto r = testing::run_cli("calibrate " + two + " --json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("at least 3"), std::string::npos) << r.err;
  const std::string bad_fx = testing::write_temp(
      "bad_fx.json", R"({"intrinsics": {"fx": -900, "fy": 900, "cx": 512, "cy": 384, "width": 1024, "height": 768}, "labels": []})");
  const auto f = testing::run_cli("calibrate " + bad_fx);
  EXPECT_EQ(f.exit_code, 2);
  EXPECT_NE(f.err.find("fx"), std::string::npos) << f.err;
  EXPECT_NE(f.err.find("bad_fx.json"), std::string::npos) << f.err;
  const auto missing = testing::run_cli("calibrate /nonexistent/labels.json");
  EXPECT_EQ(missing.exit_code, 2);
}

}  // namespace
}  // namespace kinsweep
