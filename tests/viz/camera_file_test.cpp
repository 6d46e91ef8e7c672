// Camera and labels files: round trips, and every malformed input is an Error naming the field
// and the file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/viz/camera_file.hpp"
#include "kinsweep/viz/frame_poses.hpp"
#include "kinsweep/viz/labels_file.hpp"

namespace kinsweep::viz {
namespace {

using json = nlohmann::json;

std::string temp_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("kinsweep_camera_file_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

json intrinsics_json() { return {{"fx", 900}, {"fy", 901}, {"cx", 511.5}, {"cy", 383.5}, {"width", 1024}, {"height", 768}}; }

/// The Error message of f(), or "" when it does not throw.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CameraFile, RoundTripsFixedAndAttachedCameras) {
  Camera fixed;
  fixed.intrinsics = parse_intrinsics(intrinsics_json());
  fixed.intrinsics.distortion = {-0.1, 0.02, 0.001, 0.002, 0.0};
  fixed.X_camera_root = Eigen::Translation3d(0.1, -2, 1.5) * Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized());
  const std::string path = temp_file("fixed.json", "");
  save_camera(path, fixed);
  const Camera back = load_camera(path);
  EXPECT_TRUE(back.attached_frame.empty());
  EXPECT_LT((back.X_camera_root.matrix() - fixed.X_camera_root.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(back.intrinsics.distortion, fixed.intrinsics.distortion);
  EXPECT_EQ(back.intrinsics.width, 1024);
  EXPECT_DOUBLE_EQ(back.intrinsics.fy, 901);

  Camera head;
  head.intrinsics = fixed.intrinsics;
  head.attached_frame = "head";
  head.X_camera_frame = Eigen::Translation3d(0.1, 0, 0.05) * Eigen::AngleAxisd(-1.2, Vec3::UnitY());
  const Camera head_back = parse_camera(camera_to_json(head));
  EXPECT_EQ(head_back.attached_frame, "head");
  EXPECT_LT((head_back.X_camera_frame.matrix() - head.X_camera_frame.matrix()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CameraFile, ExtraKeysOfTheCalibrateOutputAreAllowed) {
  json doc = {{"intrinsics", intrinsics_json()},
              {"T_camera_root", {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 3}, {0, 0, 0, 1}}},
              {"rms_px", 0.4}, {"warnings", json::array()}};
  EXPECT_NO_THROW(parse_camera(doc));
}

TEST(CameraFile, InvalidIntrinsicsNameTheField) {
  auto with = [](const char* key, json value) {
    json j = intrinsics_json();
    j[key] = value;
    return error_of([&] { parse_intrinsics(j, "cam.json: intrinsics"); });
  };
  EXPECT_NE(with("fx", 0).find("fx"), std::string::npos);
  EXPECT_NE(with("fy", -3).find("fy"), std::string::npos);
  EXPECT_NE(with("width", 0).find("width"), std::string::npos);
  EXPECT_NE(with("height", 12.5).find("height"), std::string::npos);
  EXPECT_NE(with("cx", NAN).find("cx"), std::string::npos);
  EXPECT_NE(with("cy", INFINITY).find("cy"), std::string::npos);
  EXPECT_NE(with("fx", "900").find("fx"), std::string::npos);
  EXPECT_NE(with("distortion", json::array({0, 0, 0, 0, 0, 0})).find("distortion"), std::string::npos);
  EXPECT_NE(with("distortion", json::array({0, NAN})).find("distortion[1]"), std::string::npos);
  EXPECT_NE(with("focal", 3).find("unknown key 'focal'"), std::string::npos);
  json missing = intrinsics_json();
  missing.erase("cy");
  EXPECT_NE(error_of([&] { parse_intrinsics(missing, "cam.json"); }).find("missing 'cy'"), std::string::npos);
  EXPECT_NE(with("fx", 0).find("cam.json"), std::string::npos);
}

TEST(CameraFile, InvalidTransformsAreErrors) {
  const json ok = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 3}, {0, 0, 0, 1}};
  EXPECT_NO_THROW(parse_transform(ok, "T"));
  json scaled = ok;
  scaled[0][0] = 2;
  EXPECT_NE(error_of([&] { parse_transform(scaled, "T"); }).find("rotation"), std::string::npos);
  json mirrored = ok;
  mirrored[2][2] = -1;
  EXPECT_NE(error_of([&] { parse_transform(mirrored, "T"); }).find("rotation"), std::string::npos);
  json last = ok;
  last[3][0] = 1;
  EXPECT_NE(error_of([&] { parse_transform(last, "T"); }).find("last row"), std::string::npos);
  json nan = ok;
  nan[1][3] = NAN;
  EXPECT_NE(error_of([&] { parse_transform(nan, "T"); }).find("T[1][3]"), std::string::npos);
  EXPECT_NE(error_of([&] { parse_transform(json::array({1, 2, 3}), "T"); }).find("4x4"), std::string::npos);
  // Exactly one of the two pose forms.
  json both = {{"intrinsics", intrinsics_json()}, {"T_camera_root", ok}, {"frame", "head"}, {"T_camera_frame", ok}};
  EXPECT_NE(error_of([&] { parse_camera(both, "c.json"); }).find("either"), std::string::npos);
  json neither = {{"intrinsics", intrinsics_json()}};
  EXPECT_NE(error_of([&] { parse_camera(neither, "c.json"); }).find("either"), std::string::npos);
}

TEST(CameraFile, MalformedFilesNameThePath) {
  const std::string path = temp_file("broken.json", "{\"intrinsics\": {");
  EXPECT_NE(error_of([&] { load_camera(path); }).find(path), std::string::npos);
  EXPECT_NE(error_of([&] { load_camera(path); }).find("malformed JSON"), std::string::npos);
  EXPECT_NE(error_of([&] { load_camera("/nonexistent/camera.json"); }).find("/nonexistent/camera.json"), std::string::npos);
}

TEST(LabelsFile, RootFrameLabelsNeedNoModel) {
  const json doc = {{"intrinsics", intrinsics_json()},
                    {"labels", {{{"pixel", {10, 20}}, {"point", {1, 2, 3}}, {"name", "nose"}},
                                {{"pixel", {30, 40}}, {"point", {4, 5, 6}}}}}};
  const Labels l = parse_labels(doc, {});
  ASSERT_EQ(l.correspondences.size(), 2u);
  EXPECT_EQ(l.correspondences[0].name, "nose");
  EXPECT_EQ(l.correspondences[1].point, Vec3(4, 5, 6));
  EXPECT_EQ(l.correspondences[1].pixel, Eigen::Vector2d(30, 40));
  EXPECT_TRUE(l.camera_frame.empty());
}

TEST(LabelsFile, ErrorsNameTheLabel) {
  auto err = [](json label, const LabelsContext& context = {}) {
    const json doc = {{"intrinsics", intrinsics_json()}, {"labels", {{{"pixel", {1, 2}}, {"point", {0, 0, 1}}}, label}}};
    return error_of([&] { parse_labels(doc, context, "labels.json"); });
  };
  EXPECT_NE(err({{"pixel", {1, 2}}, {"name", "elbow"}}).find("labels[1] ('elbow'): missing 'point'"), std::string::npos);
  EXPECT_NE(err({{"pixel", {1}}, {"point", {0, 0, 1}}}).find("labels[1].pixel"), std::string::npos);
  EXPECT_NE(err({{"pixel", {1, NAN}}, {"point", {0, 0, 1}}}).find("pixel[1]"), std::string::npos);
  EXPECT_NE(err({{"pixel", {1, 2}}, {"point", {0, "x", 1}}}).find("point[1]"), std::string::npos);
  EXPECT_NE(err({{"pixel", {1, 2}}, {"point", {0, 0, 1}}, {"colour", 1}}).find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(err({{"pixel", {1, 2}}, {"point", {0, 0, 1}}, {"link", "head"}}).find("--model"), std::string::npos);
  const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf");
  LabelsContext context;
  context.model = &model;
  EXPECT_NE(err({{"pixel", {1, 2}}, {"point", {0, 0, 1}}, {"link", "tail"}}, context).find("'tail'"), std::string::npos);
  EXPECT_NE(err({{"pixel", {1, 2}}, {"point", {0, 0, 1}}, {"link", "head"}, {"state", {{"joints", {{"neck_j9", {{"position", 1}}}}}}}},
                context)
                .find("neck_j9"),
            std::string::npos);
  EXPECT_NE(error_of([&] { parse_labels(json{{"labels", json::array()}}, {}, "labels.json"); }).find("missing 'intrinsics'"),
            std::string::npos);
}

TEST(LabelsFile, LinkLabelsUseTheirStateAndTheCameraFrame) {
  const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf");
  const std::string state_path = temp_file("neck.json", R"({"joints": {"neck_j1": {"position": 0.5}, "vehicle": {"pose": [1, 2, 0.3]}}})");
  const json doc = {{"intrinsics", intrinsics_json()},
                    {"state", std::filesystem::path(state_path).filename().string()},  // relative to the labels file
                    {"labels",
                     {{{"pixel", {1, 2}}, {"point", {0.1, 0, 0}}, {"link", "head"}},
                      {{"pixel", {1, 2}}, {"point", {0.1, 0, 0}}, {"link", "head"}, {"state", {{"joints", json::object()}}}},
                      {{"pixel", {1, 2}}, {"point", {0.5, 0.5, 0.5}}}}}};
  const std::string labels_path = temp_file("labels.json", doc.dump());
  const Labels l = load_labels(labels_path, {&model, nullptr, ""});
  const auto X_moved = frame_poses(model, State::null(model));
  const std::size_t head = static_cast<std::size_t>(model.find_frame("head"));
  // Label 1 has its own (null) state; label 0 uses the file's state; label 2 is in the root.
  EXPECT_LT((l.correspondences[1].point - X_moved[head] * Vec3(0.1, 0, 0)).norm(), 1e-12);
  EXPECT_GT((l.correspondences[0].point - l.correspondences[1].point).norm(), 0.5);
  EXPECT_EQ(l.correspondences[2].point, Vec3(0.5, 0.5, 0.5));

  // With the camera on the head, head-frame labels stay in the head frame whatever the state.
  const Labels on_head = load_labels(labels_path, {&model, nullptr, "head"});
  EXPECT_EQ(on_head.camera_frame, "head");
  EXPECT_LT((on_head.correspondences[0].point - Vec3(0.1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((on_head.correspondences[1].point - Vec3(0.1, 0, 0)).norm(), 1e-12);
  EXPECT_NE(error_of([&] { load_labels(labels_path, {&model, nullptr, "antenna"}); }).find("'antenna'"), std::string::npos);
}

TEST(FramePoses, MatchesTheJointChain) {
  const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf");
  State s = State::null(model);
  const int vehicle = model.find_input("vehicle"), torso = model.find_input("torso_j1");
  s.inputs[static_cast<std::size_t>(vehicle)].mode = InputState::Mode::Pose;
  s.inputs[static_cast<std::size_t>(vehicle)].xyz = Vec3(1, 2, 0);
  s.inputs[static_cast<std::size_t>(vehicle)].rpy = Vec3(0, 0, M_PI / 2);
  s.inputs[static_cast<std::size_t>(torso)].mode = InputState::Mode::Interval;
  s.inputs[static_cast<std::size_t>(torso)].interval = {0.4, 0.6};  // midpoint 0.5
  const auto X = frame_poses(model, s);
  const Isometry& base = X[static_cast<std::size_t>(model.find_frame("base_link"))];
  EXPECT_LT((base.translation() - Vec3(1, 2, 0)).norm(), 1e-12);
  EXPECT_LT((base.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-12);
  const Isometry& torso1 = X[static_cast<std::size_t>(model.find_frame("torso_1"))];
  EXPECT_LT((torso1.translation() - Vec3(1, 2, 0.49)).norm(), 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(base.linear().transpose() * torso1.linear()).angle(), 0.5, 1e-12);
  State wrong;
  EXPECT_THROW(frame_poses(model, wrong), Error);
}

}  // namespace
}  // namespace kinsweep::viz
