// `kinsweep render` and `kinsweep overlay`: the volumes drawn from a camera file land on the
// robot of a synthetic image taken through the same camera; the video path end to end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <fstream>
#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "cli_run.hpp"
#include "support/scratch.hpp"

namespace kinsweep::testing {
namespace {

namespace fs = std::filesystem;

const std::string kData = KINSWEEP_TEST_DATA;
const std::string kPanda = kData + "/panda/panda_primitives.urdf --srdf " + kData + "/panda/panda.srdf";
const std::string kPandaState = kData + "/ar/overlay_panda_state.json";
const std::string kPandaCamera = kData + "/ar/overlay_panda_camera.json";
const std::string kJustin = kData + "/justin_like/justin_like.urdf";

/// Pixels where a differs from b (any channel).
cv::Mat differs(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  cv::Mat mask = d.reshape(1, d.rows * d.cols);
  cv::Mat any;
  cv::reduce(mask, any, 1, cv::REDUCE_MAX);
  return any.reshape(1, a.rows) > 0;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
  return either > 0 ? both / either : 0.0;
}

/// The panda camera file, edited, written to `dir`.
std::string edited_camera(const TempDir& dir, const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
  std::ifstream in(kPandaCamera);
  nlohmann::json doc = nlohmann::json::parse(in);
  edit(doc);
  return dir.write(name, doc.dump());
}

class Overlay : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("overlay_cli_" + std::to_string(::getpid()));  // ctest runs tests side by side
    render_ = (dir_->path / "panda.png").string();
    const CliRun r = run_cli("render " + kPanda + " --state " + kPandaState + " --camera " + kPandaCamera + " --out " + render_);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static TempDir* dir_;
  static std::string render_;
};
TempDir* Overlay::dir_ = nullptr;
std::string Overlay::render_;

TEST_F(Overlay, VolumesSitOnTheRobotOfTheSyntheticImage) {
  const cv::Mat image = cv::imread(render_, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  ASSERT_EQ(image.cols, 640);
  const cv::Mat background(image.size(), CV_8UC3, cv::Scalar(48, 40, 36));  // SyntheticOptions' plain background
  const cv::Mat robot = differs(image, background);
  ASSERT_GT(cv::countNonZero(robot), 5000);  // the robot is in view

  const auto overlay_mask = [&](const std::string& camera, const std::string& name) {
    const std::string out = (dir_->path / name).string();
    const CliRun r = run_cli("overlay " + kPanda + " --state " + kPandaState + " --camera " + camera + " --image " + render_ +
                             " --out " + out + " --no-legend");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("verdict: SAFE"), std::string::npos) << r.out;
    const cv::Mat drawn = cv::imread(out, cv::IMREAD_COLOR);
    return drawn.empty() ? cv::Mat(image.size(), CV_8U, cv::Scalar(0)) : differs(drawn, image);
  };
  // Slow motion: the swept volumes hug the bodies, so the changed pixels are the robot's.
  const double matched = iou(robot, overlay_mask(kPandaCamera, "overlay.png"));
  EXPECT_GT(matched, 0.9);
  // The same overlay through a camera 10 cm off misses much of the robot: the check has teeth.
  const std::string moved = edited_camera(*dir_, "moved.json", [](nlohmann::json& d) {
    d["T_camera_root"][0][3] = d["T_camera_root"][0][3].get<double>() + 0.1;
  });
  EXPECT_LT(iou(robot, overlay_mask(moved, "moved.png")), matched - 0.3);
}

TEST_F(Overlay, CameraAttachedToALinkFollowsIt) {
  // panda_link1 is at (0, 0, 0.333) rotated by panda_joint1 = 0.3 about z: a camera attached
  // there with T_camera_frame = T_camera_root · X_root_link1 sees exactly what the fixed one sees.
  const std::string attached = edited_camera(*dir_, "attached.json", [](nlohmann::json& d) {
    Eigen::Matrix4d T_camera_root;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) T_camera_root(r, c) = d["T_camera_root"][r][c].get<double>();
    Eigen::Matrix4d X_root_link1 = Eigen::Matrix4d::Identity();
    X_root_link1.block<3, 3>(0, 0) = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X_root_link1(2, 3) = 0.333;
    const Eigen::Matrix4d T = T_camera_root * X_root_link1;
    d.erase("T_camera_root");
    d["frame"] = "panda_link1";
    d["T_camera_frame"] = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) d["T_camera_frame"].push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  });
  const std::string out = (dir_->path / "attached.png").string();
  const CliRun r = run_cli("render " + kPanda + " --state " + kPandaState + " --camera " + attached + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat a = cv::imread(render_, cv::IMREAD_COLOR), b = cv::imread(out, cv::IMREAD_COLOR);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_LT(cv::countNonZero(differs(a, b)), 50);  // rounding at a few edge pixels at most
}

TEST(OverlayErrors, InputErrorsExitTwoAndNameTheInput) {
  const TempDir dir("overlay_errors_" + std::to_string(::getpid()));
  const std::string out = (dir.path / "never.png").string();
  const std::string small = (dir.path / "small.png").string();
  cv::imwrite(small, cv::Mat(100, 100, CV_8UC3, cv::Scalar(0, 0, 0)));  // the camera is 640x480
  CliRun r = run_cli("overlay " + kPanda + " --state " + kPandaState + " --camera " + kPandaCamera + " --image " + small +
                     " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("100x100"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("verdict: STOP"), std::string::npos) << r.err;
  r = run_cli("overlay " + kPanda + " --camera " + kPandaCamera + " --image " + small + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--state"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(OverlayVideo, ReplaysALogOverAnImageSequence) {
  const TempDir dir("overlay_video_" + std::to_string(::getpid()));
  const std::string camera = kData + "/ar/overlay_justin_like_camera.json";
  const std::string still = (dir.path / "still.png").string();
  CliRun r = run_cli("render " + kJustin + " --state " + kData + "/ar/overlay_justin_like_state.json --camera " + camera +
                     " --out " + still + " --segments 12");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  fs::create_directories(dir.path / "frames");
  for (int i = 0; i < 5; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%04d.png", i);
    fs::copy_file(still, dir.path / "frames" / name);
  }
  const std::string log = kData + "/ar/overlay_justin_like_log.csv";
  const std::string video = (dir.path / "out.avi").string();
  // Image sequences carry no time: --fps is required.
  r = run_cli("overlay " + kJustin + " --video --log " + log + " --camera " + camera + " --frames " +
              (dir.path / "frames/%04d.png").string() + " --out " + video);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--fps"), std::string::npos) << r.err;

  r = run_cli("overlay " + kJustin + " --video --log " + log + " --camera " + camera + " --frames " +
              (dir.path / "frames/%04d.png").string() + " --fps 10 --segments 8 --out " + video);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("5 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("5/5"), std::string::npos) << r.err;  // the progress bar's last state

  cv::VideoCapture in(video);
  ASSERT_TRUE(in.isOpened());
  std::vector<cv::Mat> frames;
  for (cv::Mat f; in.read(f);) frames.push_back(f.clone());
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_EQ(frames[0].cols, 640);
  EXPECT_EQ(frames[0].rows, 480);
  // Every frame carries the overlay; the arm moves through the log, so first and last differ.
  const cv::Mat plain = cv::imread(still, cv::IMREAD_COLOR);
  cv::Mat d;
  for (const cv::Mat& f : frames) {
    cv::absdiff(f, plain, d);
    EXPECT_GT(cv::mean(d)[1], 5.0);
  }
  cv::absdiff(frames.front(), frames.back(), d);
  EXPECT_GT(cv::countNonZero(d.reshape(1) > 40), 300);

  // A folder of images works as a sequence too; a log naming an unknown joint is an input error;
  // frames past the log's end show its last sample, and say so.
  const std::string short_log = dir.write("short.csv", "time,left_arm_j1\n0,0\n0.1,0\n0.2,0\n");
  const std::string bad_joint = dir.write("bad_joint.csv", "time,elbow\n0,0\n");
  r = run_cli("overlay " + kJustin + " --video --log " + bad_joint + " --camera " + camera + " --frames " +
              (dir.path / "frames").string() + " --fps 10 --out " + video);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad_joint.csv' line 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown joint 'elbow'"), std::string::npos) << r.err;
  r = run_cli("overlay " + kJustin + " --video --log " + short_log + " --camera " + camera + " --frames " +
              (dir.path / "frames").string() + " --fps 10 --segments 8 --out " + video);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("follow the log's last sample"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace kinsweep::testing
