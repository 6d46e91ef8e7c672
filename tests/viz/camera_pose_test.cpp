// Camera projection and the camera pose from labelled points: accuracy on synthetic labels of
// justin_like (the issue's bound: < 1 cm and < 0.2 deg at 0.5 px noise, camera 3 m away),
// distortion round trips, degenerate label sets, outliers, head cameras.
#include <gtest/gtest.h>

#include <random>

#include <nlohmann/json.hpp>

#include "kinsweep/core/error.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/viz/camera.hpp"
#include "kinsweep/viz/camera_pose.hpp"
#include "kinsweep/viz/frame_poses.hpp"
#include "kinsweep/viz/labels_file.hpp"

namespace kinsweep::viz {
namespace {

constexpr double kDeg = M_PI / 180.0;

Intrinsics pinhole() {
  Intrinsics in;
  in.width = 1024;
  in.height = 768;
  in.fx = in.fy = 900;
  in.cx = 511.5;
  in.cy = 383.5;
  return in;
}

Intrinsics distorted() {
  Intrinsics in = pinhole();
  in.fy = 905;
  in.distortion = {-0.25, 0.08, 0.001, -0.0007, -0.01};
  return in;
}

const Model& justin() {
  static const Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf");
  return model;
}

State arms_forward(const Model& model) {
  return parse_state(nlohmann::json::parse(R"({"joints": {"vehicle": {"pose": [0, 0, -1.5708]},
    "torso_j1": {"position": 0.25}, "torso_j2": {"position": 0.15}, "left_arm_j1": {"position": -1.1},
    "right_arm_j1": {"position": 0.9}, "right_arm_j3": {"position": 0.6}}})"),
                     model);
}

bool is_robot(const Model& model, int frame) {
  for (int f = frame; f > 0; f = model.frames()[static_cast<std::size_t>(f)].parent)
    if (model.joints()[static_cast<std::size_t>(model.frames()[static_cast<std::size_t>(f)].parent_joint)].kind !=
        JointKind::Fixed)
      return true;
  return false;
}

/// One point per robot body (29 on justin_like), in the root frame.
std::vector<Vec3> body_points(const Model& model, const State& state) {
  const auto X = frame_poses(model, state);
  std::vector<Vec3> out;
  for (const Body& b : model.bodies()) {
    if (!is_robot(model, b.frame)) continue;
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : b.shape.points) c += p;
    out.push_back(X[static_cast<std::size_t>(b.frame)] * (c / static_cast<double>(b.shape.points.size())));
  }
  return out;
}

std::vector<Correspondence> synthetic(const Intrinsics& in, const Isometry& X_camera_root, const std::vector<Vec3>& p,
                                      double sigma_px, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma_px);
  const auto px = project(in, X_camera_root, p);
  std::vector<Correspondence> out;
  for (std::size_t i = 0; i < p.size(); ++i) out.push_back({px[i] + Eigen::Vector2d(n(rng), n(rng)), p[i], ""});
  return out;
}

bool has_warning(const CameraPose& pose, const std::string& word) {
  for (const auto& w : pose.warnings)
    if (w.find(word) != std::string::npos) return true;
  return false;
}

TEST(Camera, ProjectAndPixelRayRoundTripWithDistortion) {
  const Intrinsics in = distorted();
  const Isometry X_camera_root = look_at(Vec3(2.0, -2.5, 1.6), Vec3(0, 0, 1));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 p(u(rng), u(rng), 1.0 + u(rng));
    const auto px = project(in, X_camera_root, std::span<const Vec3>(&p, 1))[0];
    ASSERT_TRUE(px.allFinite());
    if (px.x() < 0 || px.y() < 0 || px.x() > in.width || px.y() > in.height) continue;
    const Ray ray = pixel_ray(in, X_camera_root, px);
    EXPECT_NEAR(ray.direction_root.norm(), 1.0, 1e-12);
    EXPECT_LT((ray.origin_root - Vec3(2.0, -2.5, 1.6)).norm(), 1e-12);
    // The point lies on the ray, and a point farther along the ray has the same pixel.
    const Vec3 d = p - ray.origin_root;
    EXPECT_LT((d - d.dot(ray.direction_root) * ray.direction_root).norm(), 1e-7 * d.norm());
    const Vec3 q = ray.origin_root + 5.0 * ray.direction_root;
    EXPECT_LT((project(in, X_camera_root, std::span<const Vec3>(&q, 1))[0] - px).norm(), 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 300);  // most samples are in the image: the test is not vacuous
}

TEST(Camera, PointsBehindTheCameraHaveNaNPixels) {
  const Isometry X = look_at(Vec3(0, 0, 0), Vec3(1, 0, 0));
  const std::vector<Vec3> p{{2, 0, 0}, {-2, 0, 0}, {0, 1, 0}};
  const auto px = project(pinhole(), X, p);
  EXPECT_NEAR(px[0].x(), 511.5, 1e-9);  // straight ahead: the principal point
  EXPECT_NEAR(px[0].y(), 383.5, 1e-9);
  EXPECT_TRUE(std::isnan(px[1].x()) && std::isnan(px[1].y()));
  EXPECT_TRUE(std::isnan(px[2].x()));  // in the camera plane
}

TEST(Camera, LookAtAxesAreOpenCvConvention) {
  const Isometry X_camera_root = look_at(Vec3(0, 0, 1), Vec3(1, 0, 1));
  const Isometry X_root_camera = X_camera_root.inverse();
  EXPECT_LT((X_root_camera.linear().col(2) - Vec3(1, 0, 0)).norm(), 1e-12);   // z forward
  EXPECT_LT((X_root_camera.linear().col(1) - Vec3(0, 0, -1)).norm(), 1e-12);  // y down
  EXPECT_LT((X_root_camera.linear().col(0) - Vec3(0, -1, 0)).norm(), 1e-12);  // x right
  EXPECT_THROW(look_at(Vec3(0, 0, 0), Vec3(0, 0, 1)), Error);  // up along the view
  EXPECT_THROW(look_at(Vec3(1, 1, 1), Vec3(1, 1, 1)), Error);
}

TEST(CameraPose, TwentyNineLabelsMeetTheIssueBound) {
  const Model& model = justin();
  const std::vector<Vec3> p = body_points(model, arms_forward(model));
  ASSERT_EQ(p.size(), 29u);
  double worst_pos = 0, worst_rot = 0, worst_cond = 0;
  for (const Intrinsics& in : {pinhole(), distorted()}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      // Camera 3 m from the robot, from varying directions.
      const double az = -1.2 + 0.3 * static_cast<double>(seed);
      const Vec3 eye = Vec3(0, 0, 1.0) + 3.0 * Vec3(std::sin(az) * 0.95, -std::cos(az) * 0.95, 0.3).normalized();
      const Isometry X_true = look_at(eye, Vec3(0, 0, 1.0));
      const auto labels = synthetic(in, X_true, p, 0.5, seed);
      const CameraPose pose = calibrate(in, labels);
      const double pos = position_error(pose.X_camera_ref, X_true), rot = rotation_error(pose.X_camera_ref, X_true);
      worst_pos = std::max(worst_pos, pos);
      worst_rot = std::max(worst_rot, rot);
      worst_cond = std::max(worst_cond, pose.condition_number);
      EXPECT_LT(pos, 0.01) << "seed " << seed;
      EXPECT_LT(rot, 0.2 * kDeg) << "seed " << seed;
      EXPECT_NEAR(pose.rms_px, 0.5 * std::sqrt(2.0), 0.25);  // per-label image distance: sqrt(2) sigma
      EXPECT_TRUE(pose.warnings.empty()) << pose.warnings.front();
      // The reported spread matches the error: within 5 sigma per axis.
      const Vec3 dc = pose.X_camera_ref.inverse().translation() - X_true.inverse().translation();
      for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(dc(k)), 5 * pose.std_position_m(k) + 1e-4) << "axis " << k;
      EXPECT_LT(pose.std_position_m.norm(), 0.01);
      EXPECT_LT(pose.std_rotation_rad.norm(), 0.2 * kDeg);
    }
  }
  std::printf("29 labels, 0.5 px, 16 runs: worst position error %.2f mm, rotation %.4f deg, condition %.3g\n",
              1000 * worst_pos, worst_rot / kDeg, worst_cond);
}

TEST(CameraPose, CovarianceAgreesWithMonteCarloSpread) {
  const Model& model = justin();
  const std::vector<Vec3> p = body_points(model, arms_forward(model));
  const Intrinsics in = pinhole();
  const Isometry X_true = look_at(Vec3(1.8, -2.4, 1.7), Vec3(0, 0, 1.1));
  Vec3 sum_sq = Vec3::Zero(), predicted = Vec3::Zero();
  const int runs = 60;
  for (int s = 0; s < runs; ++s) {
    const CameraPose pose = calibrate(in, synthetic(in, X_true, p, 1.0, 100 + s));
    const Vec3 dc = pose.X_camera_ref.inverse().translation() - X_true.inverse().translation();
    sum_sq += dc.cwiseProduct(dc);
    predicted += pose.std_position_m.cwiseProduct(pose.std_position_m);
  }
  for (int k = 0; k < 3; ++k) {
    const double ratio = std::sqrt(sum_sq(k) / predicted(k));
    EXPECT_GT(ratio, 0.7) << "axis " << k;
    EXPECT_LT(ratio, 1.4) << "axis " << k;
  }
}

TEST(CameraPose, FewerThanThreeLabelsIsAnError) {
  const Intrinsics in = pinhole();
  const std::vector<Correspondence> two{{{500, 400}, {0, 0, 3}, "a"}, {{600, 400}, {0.3, 0, 3}, "b"}};
  try {
    calibrate(in, two);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(calibrate(in, std::span<const Correspondence>()), Error);
}

TEST(CameraPose, BadInputsAreErrorsNamingTheLabel) {
  Intrinsics in = pinhole();
  const Isometry X = look_at(Vec3(0, -3, 1), Vec3(0, 0, 1));
  std::vector<Vec3> p{{0, 0, 1}, {0.5, 0, 1.2}, {0, 0.4, 0.5}, {-0.4, 0.2, 1.5}, {0.3, -0.3, 0.2}};
  auto labels = synthetic(in, X, p, 0.0, 1);
  labels[2].name = "elbow";
  labels[2].pixel.x() = std::numeric_limits<double>::quiet_NaN();
  try {
    calibrate(in, labels);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("elbow"), std::string::npos) << e.what();
  }
  labels = synthetic(in, X, p, 0.0, 1);
  in.fx = 0;
  EXPECT_THROW(calibrate(in, labels), Error);
}

TEST(CameraPose, ThreeLabelsWarnAboutAmbiguity) {
  const Intrinsics in = pinhole();
  const Isometry X = look_at(Vec3(0, -3, 1), Vec3(0, 0, 1));
  const std::vector<Vec3> p{{0, 0, 1.6}, {0.5, 0.2, 1.0}, {-0.4, -0.3, 0.4}};
  const CameraPose pose = calibrate(in, synthetic(in, X, p, 0.0, 1));
  EXPECT_TRUE(has_warning(pose, "only 3 labels"));
  EXPECT_LT(pose.rms_px, 1e-6);  // some P3P solution fits exactly
  EXPECT_TRUE(std::isnan(pose.std_position_m.x()));  // no redundancy: no spread estimate
}

TEST(CameraPose, DegenerateSetsWarn) {
  const Intrinsics in = pinhole();
  const Isometry X = look_at(Vec3(0.3, -3, 1.2), Vec3(0, 0, 1));
  // Set A of Fig. 6: four points (eyes, hands) at nearly one depth.
  const std::vector<Vec3> a{{0.04, -0.12, 1.75}, {-0.04, -0.12, 1.75}, {0.35, -0.05, 0.6}, {-0.35, -0.05, 0.6}};
  const CameraPose pa = calibrate(in, synthetic(in, X, a, 0.5, 2));
  EXPECT_TRUE(has_warning(pa, "same depth")) << ::testing::PrintToString(pa.warnings);
  EXPECT_TRUE(has_warning(pa, "conditioned")) << ::testing::PrintToString(pa.warnings);
  // Collinear points: the rotation about their line is free.
  const std::vector<Vec3> line{{0, 0, 0.5}, {0.1, 0.05, 0.8}, {0.2, 0.1, 1.1}, {0.3, 0.15, 1.4}, {0.4, 0.2, 1.7}};
  try {
    const CameraPose pl = calibrate(in, synthetic(in, X, line, 0.5, 3));
    EXPECT_TRUE(has_warning(pl, "collinear")) << ::testing::PrintToString(pl.warnings);
  } catch (const Error& e) {
    SUCCEED() << "collinear set rejected: " << e.what();
  }
  // Well spread points do not warn.
  const Model& model = justin();
  const CameraPose good = calibrate(in, synthetic(in, X, body_points(model, arms_forward(model)), 0.5, 4));
  EXPECT_TRUE(good.warnings.empty()) << good.warnings.front();
}

TEST(CameraPose, RansacRecoversWithTwentyPercentOutliers) {
  const Model& model = justin();
  const std::vector<Vec3> p = body_points(model, arms_forward(model));
  const Intrinsics in = pinhole();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Isometry X_true = look_at(Vec3(1.8, -2.4, 1.7), Vec3(0, 0, 1.1));
    auto labels = synthetic(in, X_true, p, 0.5, seed);
    // 6 of 29 labels (20%) clicked on the wrong feature: 30-150 px away.
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(0, 2 * M_PI), dist(30, 150);
    std::vector<std::size_t> bad;
    for (std::size_t i = seed; bad.size() < 6; i = (i + 5) % labels.size()) {
      if (std::find(bad.begin(), bad.end(), i) != bad.end()) continue;
      const double a = angle(rng), d = dist(rng);
      labels[i].pixel += d * Eigen::Vector2d(std::cos(a), std::sin(a));
      bad.push_back(i);
    }
    const CameraPose plain = calibrate(in, labels);
    EXPECT_TRUE(has_warning(plain, "large residuals"));
    CalibrateOptions robust;
    robust.ransac = true;
    const CameraPose pose = calibrate(in, labels, robust);
    EXPECT_LT(position_error(pose.X_camera_ref, X_true), 0.01) << "seed " << seed;
    EXPECT_LT(rotation_error(pose.X_camera_ref, X_true), 0.2 * kDeg) << "seed " << seed;
    EXPECT_EQ(pose.inlier_count, 23);
    for (std::size_t i : bad) EXPECT_FALSE(pose.inliers[i]) << "label " << i;
    EXPECT_TRUE(has_warning(pose, "outliers"));
    EXPECT_GT(position_error(plain.X_camera_ref, X_true), 2 * position_error(pose.X_camera_ref, X_true));
  }
}

TEST(CameraPose, HeadCameraFromLabelsInSeveralConfigurations) {
  // A camera on the head; the robot moves its neck and torso between images. Labels are given
  // in link frames with each image's state; the fit is X_camera_head.
  const Model& model = justin();
  const int head = model.find_frame("head");
  Isometry X_camera_head_true = look_at(Vec3(0.15, 0, 0.2), Vec3(1.2, 0, -0.6), Vec3::UnitZ());
  const Intrinsics in = pinhole();
  nlohmann::json labels = nlohmann::json::array();
  const char* states[] = {
      R"({"joints": {"neck_j2": {"position": 0.3}, "left_arm_j1": {"position": -1.2}, "right_arm_j1": {"position": 1.0}}})",
      R"({"joints": {"neck_j1": {"position": 0.4}, "neck_j2": {"position": 0.5}, "left_arm_j1": {"position": -0.8}, "left_arm_j3": {"position": -0.7}, "right_arm_j1": {"position": 0.7}}})",
      R"({"joints": {"neck_j1": {"position": -0.3}, "torso_j2": {"position": 0.2}, "left_arm_j1": {"position": -1.4}, "right_arm_j1": {"position": 1.3}, "right_arm_j3": {"position": 0.5}}})"};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.5);
  int count = 0;
  for (const char* s : states) {
    const State state = parse_state(nlohmann::json::parse(s), model);
    const auto X = frame_poses(model, state);
    const Isometry X_camera_root = X_camera_head_true * X[static_cast<std::size_t>(head)].inverse();
    for (const Body& b : model.bodies()) {
      if (!is_robot(model, b.frame) || b.frame == head) continue;
      for (const Vec3& p_link : b.shape.points) {
        const Vec3 p_root = X[static_cast<std::size_t>(b.frame)] * p_link;
        const auto px = project(in, X_camera_root, std::span<const Vec3>(&p_root, 1))[0];
        if (!px.allFinite() || px.x() < 0 || px.y() < 0 || px.x() > in.width || px.y() > in.height) continue;
        labels.push_back({{"pixel", {px.x() + noise(rng), px.y() + noise(rng)}},
                          {"point", {p_link.x(), p_link.y(), p_link.z()}},
                          {"link", model.frames()[static_cast<std::size_t>(b.frame)].name},
                          {"state", nlohmann::json::parse(s)}});
        ++count;
      }
    }
  }
  ASSERT_GT(count, 20);
  const nlohmann::json doc = {{"intrinsics", {{"fx", in.fx}, {"fy", in.fy}, {"cx", in.cx}, {"cy", in.cy},
                                              {"width", in.width}, {"height", in.height}}},
                              {"frame", "head"},
                              {"labels", labels}};
  LabelsContext context;
  context.model = &model;
  const Labels resolved = parse_labels(doc, context);
  EXPECT_EQ(resolved.camera_frame, "head");
  const CameraPose pose = calibrate(resolved.intrinsics, resolved.correspondences);
  EXPECT_LT(position_error(pose.X_camera_ref, X_camera_head_true), 0.005);
  EXPECT_LT(rotation_error(pose.X_camera_ref, X_camera_head_true), 0.2 * kDeg);
}

}  // namespace
}  // namespace kinsweep::viz
