// The self filter on a synthetic depth frame whose truth is known per pixel: the robot's own
// points must all go once the padding covers the depth quantisation, and every point of a
// known obstacle must stay.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/io/load_model.hpp"
#include "kinsweep/io/state_file.hpp"
#include "kinsweep/sensing/cloud_filter.hpp"
#include "kinsweep/viz/depth_render.hpp"
#include "kinsweep/viz/frame_poses.hpp"
#include "support/scratch.hpp"

namespace kinsweep::viz {
namespace {

constexpr double kDepthScale = 0.001;  // 1 mm units, as a Kinect's 16-bit frames

TEST(DepthRender, SphereDepthIsAnalytic) {
  const Intrinsics in{.fx = 200, .fy = 200, .cx = 39.5, .cy = 29.5, .width = 80, .height = 60};
  const Isometry X_camera_root = look_at(Vec3(0, -2, 0), Vec3::Zero());
  const Ssch ball{{Vec3::Zero()}, 0.3};
  const DepthRender r = render_depth(in, X_camera_root, std::span<const Ssch>(&ball, 1));
  // The ray through (u, v) meets the ball at t = b - sqrt(b² - c) with z = t·d_z.
  int hits = 0;
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      const Ray ray = pixel_ray(in, X_camera_root, {u, v});
      const Vec3 oc = -ray.origin_root;
      const double b = oc.dot(ray.direction_root), disc = b * b - (oc.squaredNorm() - 0.09);
      const float z = r.depth.at<float>(v, u);
      if (disc < 1e-6) {  // grazing rays may be missed; a miss must be a true miss otherwise
        if (disc < -1e-6) EXPECT_TRUE(std::isnan(z)) << u << "," << v;
        continue;
      }
      const double d_z = (X_camera_root.linear() * ray.direction_root).z();
      ASSERT_FALSE(std::isnan(z)) << u << "," << v;
      EXPECT_NEAR(z, (b - std::sqrt(disc)) * d_z, 1e-5);
      EXPECT_EQ(r.label.at<int>(v, u), 0);
      ++hits;
    }
  EXPECT_GT(hits, 300);
}

TEST(DepthRender, BackProjectionInvertsTheRender) {
  Intrinsics in{.fx = 150, .fy = 160, .cx = 31.0, .cy = 24.5, .width = 64, .height = 48};
  in.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  const Isometry X_camera_root = look_at(Vec3(0.3, -1.5, 0.4), Vec3(0, 0, 0.1));
  const Ssch box = box_volume(Vec3(0, 0, 0.1), Vec3(0.3, 0.2, 0.25));
  const DepthRender r = render_depth(in, X_camera_root, std::span<const Ssch>(&box, 1));
  const std::vector<Vec3> p = back_project(r.depth, in);
  const Isometry X_root_camera = X_camera_root.inverse();
  int hits = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p[i].x())) continue;
    const Vec3 q = X_root_camera * p[i];
    const Vec3 c = Vec3(0, 0, 0.1);
    // On the box surface: inside the box grown by float rounding, and on one face.
    const Vec3 a = (q - c).cwiseAbs() - Vec3(0.3, 0.2, 0.25);
    EXPECT_LT(a.maxCoeff(), 1e-5);
    EXPECT_GT(a.maxCoeff(), -1e-5);
    ++hits;
  }
  EXPECT_GT(hits, 500);
}

struct Frame {
  Model model;
  State state;
  Intrinsics intrinsics{.fx = 300, .fy = 300, .cx = 159.5, .cy = 119.5, .width = 320, .height = 240};
  Isometry X_camera_root;
  std::vector<Ssch> obstacles_root;
  DepthRender render;
};

Frame make_frame() {
  Model model = load_model(std::string(KINSWEEP_TEST_DATA) + "/justin_like/justin_like.urdf");
  const nlohmann::json doc = {{"joints",
                               {{"torso_j2", {{"position", 0.2}}},
                                {"left_arm_j1", {{"position", 0.4}}},
                                {"left_arm_j3", {{"position", -1.2}}},
                                {"right_arm_j2", {{"position", 0.5}}}}}};
  State state = parse_state(doc, model);
  Frame f{std::move(model), std::move(state)};
  // A depth camera in front of the robot, looking at the torso and arms.
  f.X_camera_root = look_at(Vec3(2.2, -1.4, 1.5), Vec3(0.2, 0.0, 0.9));
  // The known obstacles: a ball in front of the robot and a box beside it.
  f.obstacles_root = {Ssch{{Vec3(0.95, -0.45, 1.0)}, 0.12}, box_volume(Vec3(0.9, 0.55, 0.6), Vec3(0.15, 0.1, 0.2))};
  f.render = render_depth(f.model, f.state, f.intrinsics, f.X_camera_root, f.obstacles_root);
  return f;
}

/// The bodies at the capture configuration in the camera (cloud) frame.
std::vector<Ssch> self_bodies_camera(const Frame& f) {
  const std::vector<Isometry> X_root_frame = frame_poses(f.model, f.state);
  std::vector<Ssch> bodies;
  for (const Body& body : f.model.bodies())
    bodies.push_back(transformed(f.X_camera_root * X_root_frame[static_cast<std::size_t>(body.frame)], body.shape));
  return bodies;
}

TEST(SelfFilter, RobotPointsGoObstaclePointsStay) {
  const Frame f = make_frame();
  const int n_bodies = static_cast<int>(f.model.bodies().size());
  const std::vector<Ssch> self = self_bodies_camera(f);

  // The obstacles stand clear of the robot by more than any padding used below.
  constexpr double kPadding = 0.005;
  for (const Ssch& o : f.obstacles_root) {
    const Ssch o_camera = transformed(f.X_camera_root, o);
    for (const Ssch& b : self) ASSERT_GT(ssch_distance(o_camera.view(), b.view()).distance, 4 * kPadding);
  }

  // Through a 16-bit file in millimetres, as a depth camera writes it.
  const testing::TempDir dir("self_filter");
  const std::string path = (dir.path / "depth.png").string();
  ASSERT_TRUE(cv::imwrite(path, to_depth16(f.render.depth, kDepthScale)));
  const cv::Mat read = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(read.type(), CV_16UC1);
  const std::vector<Vec3> cloud = back_project(read, f.intrinsics, kDepthScale);

  // Truth per pixel: which points are the robot's and which the obstacles'.
  std::vector<Vec3> robot, obstacle, all;
  double worst_shift = 0.0;  // how far quantisation moved a robot point off its ray's true hit
  for (int v = 0; v < f.intrinsics.height; ++v)
    for (int u = 0; u < f.intrinsics.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * f.intrinsics.width + u;
      const int label = f.render.label.at<int>(v, u);
      if (label < 0) {
        EXPECT_TRUE(std::isnan(cloud[i].x())) << "a reading where nothing was hit";
        continue;
      }
      ASSERT_FALSE(std::isnan(cloud[i].x())) << "no reading at a hit pixel " << u << "," << v;
      all.push_back(cloud[i]);
      if (label < n_bodies) {
        robot.push_back(cloud[i]);
        const Vec3 exact = cloud[i] * (f.render.depth.at<float>(v, u) / cloud[i].z());
        worst_shift = std::max(worst_shift, (exact - cloud[i]).norm());
      } else {
        obstacle.push_back(cloud[i]);
      }
    }
  std::printf("depth frame: %zu robot points, %zu obstacle points, quantisation shift <= %.3g mm\n", robot.size(),
              obstacle.size(), 1000 * worst_shift);
  if (const char* dump = std::getenv("KINSWEEP_DUMP_DEPTH")) {  // to look at the frame
    cv::Mat shown;
    read.convertTo(shown, CV_8U, 255.0 / 4000.0);
    cv::imwrite(dump, shown);
  }
  ASSERT_GT(robot.size(), 5000u);
  ASSERT_GT(obstacle.size(), 1000u);
  // Quantisation moves a reading by at most half a unit along z (plus the ray's slant).
  EXPECT_LE(worst_shift, 0.5 * kDepthScale * 1.25 + 1e-6);

  CloudFilter filter;
  filter.self_bodies = self;
  filter.self_padding = kPadding;  // covers the quantisation (<= 0.63 mm) with a wide margin
  std::vector<Vec3> kept;
  const CloudFilterStats robot_stats = filter_cloud(robot, filter, kept);
  EXPECT_EQ(robot_stats.self_filtered, robot.size());
  EXPECT_TRUE(kept.empty()) << kept.size() << " of the robot's own points were kept";

  const CloudFilterStats obstacle_stats = filter_cloud(obstacle, filter, kept);
  EXPECT_EQ(obstacle_stats.self_filtered, 0u);
  ASSERT_EQ(kept.size(), obstacle.size()) << "obstacle points were removed";

  // The whole organised frame, NaN pixels included: the same split.
  const CloudFilterStats stats = filter_cloud(cloud, filter, kept);
  EXPECT_EQ(stats.non_finite, cloud.size() - all.size());
  EXPECT_EQ(stats.self_filtered, robot.size());
  EXPECT_EQ(stats.points_used, obstacle.size());
  EXPECT_EQ(kept, obstacle);  // in order, every obstacle point

  // Without padding, readings quantised in front of the surface survive: the test sees them.
  filter.self_padding = 0.0;
  filter_cloud(robot, filter, kept);
  EXPECT_GT(kept.size(), robot.size() / 10);
  // A padding just above the quantisation bound suffices.
  filter.self_padding = worst_shift + 2e-6;
  filter_cloud(robot, filter, kept);
  EXPECT_TRUE(kept.empty()) << kept.size();
}

}  // namespace
}  // namespace kinsweep::viz
