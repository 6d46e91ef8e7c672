// Cloud drawing: the distance ramp, culled point distances against brute force, even
// subsampling, cell meshes inside their balls, and points landing on their pixels.
#include <gtest/gtest.h>

#include <random>

#include "kinsweep/core/error.hpp"
#include "kinsweep/distance/ssch_distance.hpp"
#include "kinsweep/viz/cloud_draw.hpp"
#include "kinsweep/viz/render.hpp"

namespace kinsweep::viz {
namespace {

TEST(CloudDraw, RampRunsRedToBlue) {
  const auto red = cloud_colour(0.0), blue = cloud_colour(0.5), beyond = cloud_colour(3.0), green = cloud_colour(0.25);
  EXPECT_EQ(red, (std::array<float, 4>{1, 0, 0, 1}));
  EXPECT_EQ(blue, (std::array<float, 4>{0, 0, 1, 1}));
  EXPECT_EQ(beyond, blue);
  EXPECT_EQ(green, (std::array<float, 4>{0, 1, 0, 1}));
  EXPECT_EQ(cloud_colour(std::nan("")), red);
  EXPECT_EQ(cloud_colour(-1.0), red);
}

TEST(CloudDraw, PointDistancesMatchBruteForceBelowTheCap) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Ssch> volumes;
  for (int k = 0; k < 6; ++k) {
    Ssch s;
    const Vec3 c(u(rng), u(rng), u(rng));
    for (int i = 0; i < 5; ++i) s.points.push_back(c + 0.2 * Vec3(u(rng), u(rng), u(rng)));
    s.radius = 0.05 * (1 + u(rng));
    volumes.push_back(s);
  }
  std::vector<SschView> views;
  for (const Ssch& s : volumes) views.push_back(s.view());
  std::vector<Vec3> points;
  for (int i = 0; i < 2000; ++i) points.push_back(1.5 * Vec3(u(rng), u(rng), u(rng)));
  points.push_back(Vec3::Constant(std::nan("")));
  const double cap = 0.4;
  const std::vector<double> d = point_distances(points, views, cap);
  ASSERT_EQ(d.size(), points.size());
  EXPECT_TRUE(std::isnan(d.back()));
  int below = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    double brute = std::numeric_limits<double>::infinity();
    for (const SschView& v : views)
      brute = std::min(brute, ssch_distance(SschView{std::span<const Vec3>(&points[i], 1), 0.0}, v).distance);
    if (brute < cap) {
      EXPECT_NEAR(d[i], brute, 1e-9);
      ++below;
    } else {
      EXPECT_GE(d[i], cap - 1e-12);
    }
  }
  EXPECT_GT(below, 200);
}

TEST(CloudDraw, SubsampleIsEvenAndBounded) {
  std::vector<Vec3> points;
  for (int i = 0; i < 1000; ++i) points.push_back(i % 4 == 3 ? Vec3::Constant(std::nan("")) : Vec3(i, 0, 0));
  const std::vector<Vec3> s = subsample(points, 100);  // 750 finite: every 8th
  EXPECT_LE(s.size(), 100u);
  EXPECT_GE(s.size(), 90u);
  for (const Vec3& p : s) EXPECT_TRUE(p.allFinite());
  EXPECT_EQ(subsample(points, 10000).size(), 750u);
  EXPECT_TRUE(subsample(points, 0).empty());
}

TEST(CloudDraw, CellMeshesLieInsideTheirBalls) {
  const std::vector<CellBall> cells = {{Vec3(0, 0, 0), 0.05}, {Vec3(1, 0, 0), 0.02}, {Vec3(0, 2, 0), 0.1}};
  const std::vector<double> d = {0.01, 0.3, 2.0};
  Isometry X = Isometry::Identity();
  X.translation() = Vec3(0.5, 0, 0);
  const std::vector<NamedMesh> meshes = cell_meshes(cells, X, d);
  ASSERT_EQ(meshes.size(), 3u);  // three bins in use
  EXPECT_EQ(meshes[0].name, "cells/0.00-0.05m");
  EXPECT_EQ(meshes.back().name, "cells/>=0.50m");
  EXPECT_EQ(meshes.back().rgba, cloud_colour(0.5));
  for (std::size_t k = 0; k < 3; ++k) {
    const CellBall& c = cells[k];
    for (const Vec3& v : meshes[k].mesh.vertices) {
      EXPECT_LE((v - (c.center + X.translation())).norm(), c.radius * (1 + 1e-12));
      EXPECT_GE((v - (c.center + X.translation())).norm(), 0.7 * c.radius);
    }
  }
  EXPECT_EQ(cell_meshes(cells, X, {}).size(), 1u);
}

TEST(CloudDraw, PointsLandOnTheirPixels) {
  const Intrinsics in{.fx = 100, .fy = 100, .cx = 49.5, .cy = 39.5, .width = 100, .height = 80};
  cv::Mat image(80, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  const std::vector<Vec3> points = {Vec3(0, 0, 2), Vec3(0.4, 0.2, 2), Vec3(0, 0, -1)};
  const std::vector<double> d = {0.0, 1.0, 0.0};
  EXPECT_EQ(draw_cloud(image, in, Isometry::Identity(), points, d, {.radius_px = 0}), 2u);
  const cv::Vec3b red = image.at<cv::Vec3b>(40, 50), blue = image.at<cv::Vec3b>(50, 70);
  const cv::Scalar r = bgr_of(cloud_colour(0.0)), b = bgr_of(cloud_colour(1.0));
  EXPECT_EQ(red, cv::Vec3b(r[0], r[1], r[2]));
  EXPECT_EQ(blue, cv::Vec3b(b[0], b[1], b[2]));
  EXPECT_EQ(cv::countNonZero(image.reshape(1)), 2);  // one channel set per pure colour
  EXPECT_THROW(draw_cloud(image, in, Isometry::Identity(), points, std::vector<double>{0.0}), Error);
}

}  // namespace
}  // namespace kinsweep::viz
